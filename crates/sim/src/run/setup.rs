//! Set-up of a run: the mesh and model of a [`SimConfig`] with its boundary conditions and
//! imperfection, the membrane-theory initial guess, the inflated reference that deflections
//! are measured from, and the record of one converged state.

use super::{Checkpoint, RunError, StepResult};
use crate::config::{EdgeCondition, Geometry, ImperfectionConfig, SimConfig};
use crate::mesh::{Mesh, Sizing};
use crate::model::ShellModel;
use crate::shell::Material;
use crate::solver::{NewtonOptions, NewtonStats};
use crate::wrinkles::measure;

/// The uniform-inflation radius change of membrane theory, ΔR = pR²(1−ν)/(2Et)
/// (e.g. Timoshenko & Woinowsky-Krieger, *Theory of plates and shells*, §105).
pub fn inflation_radius_change(mat: &Material, radius: f64, pressure: f64) -> f64 {
    pressure * radius * radius * (1.0 - mat.poisson) / (2.0 * mat.young * mat.thickness)
}

/// Builds mesh and model with boundary conditions (the pole left free).
pub fn build_model(cfg: &SimConfig) -> Result<(ShellModel, usize, Vec<f64>), RunError> {
    cfg.validate()?;
    let s = &cfg.shell;
    let mat = Material {
        young: s.young,
        poisson: s.poisson,
        thickness: s.thickness,
    };
    let m = &cfg.mesh;
    let sizing = Sizing {
        h_min: m.h_min,
        h_max: m.h_max,
        r_fine: m.r_fine,
        growth: m.growth,
    };
    let sphere = m.geometry == Geometry::Sphere || m.cap_angle >= std::f64::consts::PI - 1e-9;
    let wrinkle = crate::wrinkle_mesh::wrinkle_sizing(cfg);
    let size: &dyn crate::mesh::SizeFunction = match &wrinkle {
        Some((w, _)) => w,
        None => &sizing,
    };
    let mut mesh = if sphere {
        Mesh::sphere_two_poles_sized(s.radius, size, m.ring_jitter)
    } else {
        Mesh::cap_with_pole_fan(
            s.radius,
            m.cap_angle,
            size,
            0,
            m.ring_jitter,
            m.pole_ring_nodes,
        )
    };
    if sphere {
        // put a node of the ring next to the south pole at azimuth 0
        let k = mesh.rings.len() - 2;
        let n0 = mesh.rings[k][0];
        let az = mesh.nodes[n0][1].atan2(mesh.nodes[n0][0]);
        mesh.rotate_z(-az);
    }
    let pole = mesh.rings[0][0];
    apply_imperfection(&mut mesh, &cfg.imperfection);
    let mut model = ShellModel::new(mesh, mat, s.pressure);
    let mut x = model.x_ref.clone();
    // initial guess: the uniformly inflated sphere (membrane theory)
    let eps = inflation_radius_change(&mat, s.radius, s.pressure) / s.radius;
    if sphere {
        let sp = *model
            .mesh
            .rings
            .last()
            .and_then(|r| r.first())
            .unwrap_or(&0);
        let k = model.mesh.rings.len() - 2;
        let n0 = model.mesh.rings[k][0];
        for c in 0..3 {
            model.fixed[3 * sp + c] = true;
        }
        model.fixed[3 * n0 + 1] = true;
        model.fixed[3 * pole] = true;
        model.fixed[3 * pole + 1] = true;
        // expand about the centre and translate so that the south pole stays put
        for i in 0..model.n_nodes() {
            for c in 0..3 {
                x[3 * i + c] *= 1.0 + eps;
            }
            x[3 * i + 2] += eps * s.radius;
        }
    } else {
        let e = model.mesh.edge_ring();
        match m.edge {
            EdgeCondition::Clamped => model.clamp_ring(e),
            EdgeCondition::Pinned => model.pin_ring(e),
            EdgeCondition::Free => {}
        }
        if m.edge != EdgeCondition::Free {
            model.fixed[3 * pole] = true;
            model.fixed[3 * pole + 1] = true;
        }
        if m.edge_follows_inflation || m.edge == EdgeCondition::Free {
            for v in x.iter_mut().take(3 * model.n_nodes()) {
                *v *= 1.0 + eps;
            }
        }
    }
    Ok((model, pole, x))
}

fn force_scale(cfg: &SimConfig) -> f64 {
    let s = &cfg.shell;
    if s.pressure > 0.0 {
        s.pressure * s.radius * s.radius
    } else {
        s.young * s.thickness * s.thickness
    }
}

/// The Newton controls of a run of `cfg`: its `[solver]` keys, residuals relative to the
/// force scale pR² (Et³ without pressure), edge angles counted times the moment arm h_min.
pub fn newton_options(cfg: &SimConfig) -> NewtonOptions {
    NewtonOptions {
        force_scale: force_scale(cfg),
        rtol: cfg.solver.rtol,
        moment_arm: cfg.mesh.h_min,
        max_iter: cfg.solver.max_iter,
        stagnation_tol: cfg.solver.stagnation_rtol,
        follow_saddle: false,
        cg_iterations: cfg.solver.cg_iterations,
        refactorization: Default::default(),
    }
}

/// The model of a checkpoint's configuration and its last converged state, with the pole
/// held as the point indenter holds it: where the experiments that go on from a loaded
/// state start (seeding, dynamic relaxation, Newton traces). Returns (model, x).
pub fn loaded_state(ck: &Checkpoint) -> Result<(ShellModel, Vec<f64>), RunError> {
    let (mut model, pole, _) = build_model(&ck.config)?;
    if ck.x.len() != model.ndof() {
        return Err(RunError::Checkpoint(format!(
            "state has {} values, model {}",
            ck.x.len(),
            model.ndof()
        )));
    }
    if ck.config.indent.tip_radius != 0.0 {
        return Err(RunError::Checkpoint(
            "only the point indenter is supported (tip_radius = 0)".into(),
        ));
    }
    model.fixed[3 * pole + 2] = true;
    Ok((model, ck.x.clone()))
}

/// The uniformly inflated sphere that deflections are measured from.
#[derive(Clone, Copy, Debug)]
pub struct InflatedReference {
    /// membrane inflation strain ε = pR(1−ν)/(2Et)
    pub strain: f64,
    /// rigid lift of a whole sphere resting on its south pole \[m\]
    pub lift: f64,
    /// volume after inflation \[m³\] (NaN before it is known)
    pub volume: f64,
}

impl InflatedReference {
    /// The reference of a configuration, with the volume after inflation.
    pub fn new(cfg: &SimConfig, volume: f64) -> Self {
        let s = &cfg.shell;
        let mat = Material {
            young: s.young,
            poisson: s.poisson,
            thickness: s.thickness,
        };
        let strain = inflation_radius_change(&mat, s.radius, s.pressure) / s.radius;
        let sphere = cfg.mesh.geometry == Geometry::Sphere
            || cfg.mesh.cap_angle >= std::f64::consts::PI - 1e-9;
        InflatedReference {
            strain,
            lift: if sphere { strain * s.radius } else { 0.0 },
            volume,
        }
    }
}

/// The indenter force \[N\]: the tip's total contact force, or the pole's reaction
/// `F = −∂E/∂z_pole` from the gradient `grad` at `x` for the point indenter.
pub(super) fn indenter_force(model: &ShellModel, x: &[f64], grad: &[f64], pole: usize) -> f64 {
    match &model.tip {
        Some(tip) => tip.force(x),
        None => -grad[3 * pole + 2],
    }
}

/// The record of a converged state `x` of `model` at depth `depth` with the indenter force
/// `force` \[N\]: energies, volume and the measurements of [`crate::wrinkles`].
#[allow(clippy::too_many_arguments)]
pub(super) fn step_result(
    model: &ShellModel,
    x: &[f64],
    force: f64,
    step: usize,
    depth: f64,
    stats: NewtonStats,
    solves: usize,
    reference: &InflatedReference,
) -> StepResult {
    let (mut wm, mut wb) = (0.0, 0.0);
    for f in 0..model.topo.stencils.len() {
        let (a, b, _) = model.face_terms(x, f);
        wm += a;
        wb += b;
    }
    let volume = if reference.volume.is_finite() {
        reference.volume
    } else {
        model.volume(x)
    };
    let (measures, _) = measure(model, x, reference.strain, reference.lift, volume);
    let wrinkle_m = measures.m;
    let wrinkle_amplitude = measures.amplitude;
    StepResult {
        step,
        depth,
        force,
        membrane_energy: wm,
        bending_energy: wb,
        volume: model.volume(x),
        stats,
        solves,
        stability: None,
        wrinkle_m,
        wrinkle_amplitude,
        switched: false,
        measures: Some(measures),
    }
}

/// Applies the configured imperfection to the reference sphere (see [`ImperfectionConfig`]).
fn apply_imperfection(mesh: &mut Mesh, im: &ImperfectionConfig) {
    if im.amplitude == 0.0 {
        return;
    }
    let r = mesh.radius;
    for p in &mut mesh.nodes {
        let s = r * (p[2] / r).clamp(-1.0, 1.0).acos();
        let phi = p[1].atan2(p[0]);
        let w = im.amplitude
            * (im.m as f64 * phi).cos()
            * (-((s - im.centre) / im.width).powi(2)).exp();
        let k = 1.0 + w / r;
        for c in p.iter_mut() {
            *c *= k;
        }
    }
}
