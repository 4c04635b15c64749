//! Mesh sequencing (nested iteration): a run's last state on one mesh carried onto another
//! mesh of the same shell and converged there, the run going on from it on the new mesh.
//!
//! The loading path from the undeformed shell (the inflation, the onset of wrinkling and its
//! bracket, the changes of m) is walked on a coarse wrinkle mesh, where a Newton iteration
//! costs a fraction of a fine one; the fine mesh solves only where the path ends. The state is
//! carried by [`crate::mesh_transfer::carry_state`] (displacements interpolated in the
//! reference configuration, edge angles toward the old mesh's normal field), then solved on
//! the new mesh at the carried depth as a load step is solved ([`super::loading_path`]: the
//! wrinkled branch's tolerance, the phase of the pattern held, a solve cut by `max_iter`
//! continued, the unshifted Cholesky certificate of stability). Only a stable equilibrium is
//! recorded. The result is a checkpoint of the new configuration: the old run's records up to
//! the carried state (step 0 and the loading path: the old mesh's), the carried state's
//! record solved on the new mesh, the onset as the old run located it; the inflation (step
//! 0) is solved on the new mesh as well and δ measured from its pole (measured on the small
//! cap of the tests at δ = 1 mm: δ from the coarse mesh's inflated pole gave F 1.3 % above
//! the fine mesh's; from its own, within 2e-9). The run resumes from the checkpoint with [`super::run`].
//!
//! Only meshes of the same shell carry: the same `[shell]`, geometry, cap angle, edge
//! condition, indenter and imperfection; whole-shell runs (no `[symmetry] sectors`).

use super::descent_continuation::{DescentContinuation, CONTINUED};
use super::inflation::inflate;
use super::loading_path::{PIN_AMPLITUDE, WRINKLED_RTOL_AMPLITUDE};
use super::setup::{indenter_force, newton_options, step_result};
use super::{build_model, Checkpoint, InflatedReference, Progress, RunError};
use crate::config::SimConfig;
use crate::mesh_transfer::{carry_state, TransferReport};
use crate::solver::{Newton, NewtonOptions, PhasePin};

/// Relative tolerance on a carried depth beyond the new run's `[indent] depth`.
const DEPTH_SLACK: f64 = 1e-9;

/// Why the shells of two configurations differ, as one line (`None`: the same shell, whose
/// states carry between their meshes). `old` names the configuration carried from.
pub fn shell_difference(old: &SimConfig, new: &SimConfig, old_name: &str) -> Option<String> {
    let num = |key: &str, a: f64, b: f64| {
        (a != b).then(|| format!("{key} = {a} in {old_name}, {b} here"))
    };
    let s = (&old.shell, &new.shell);
    let m = (&old.mesh, &new.mesh);
    let i = (&old.indent, &new.indent);
    let imp = (&old.imperfection, &new.imperfection);
    let found = num("shell.radius", s.0.radius, s.1.radius)
        .or_else(|| num("shell.thickness", s.0.thickness, s.1.thickness))
        .or_else(|| num("shell.pressure", s.0.pressure, s.1.pressure))
        .or_else(|| num("shell.young", s.0.young, s.1.young))
        .or_else(|| num("shell.poisson", s.0.poisson, s.1.poisson))
        .or_else(|| num("mesh.cap_angle", m.0.cap_angle, m.1.cap_angle))
        .or_else(|| {
            (m.0.geometry != m.1.geometry).then(|| {
                format!("mesh.geometry = {:?} in {old_name}, {:?} here", m.0.geometry, m.1.geometry)
            })
        })
        .or_else(|| {
            (m.0.edge != m.1.edge)
                .then(|| format!("mesh.edge = {:?} in {old_name}, {:?} here", m.0.edge, m.1.edge))
        })
        .or_else(|| {
            (m.0.edge_follows_inflation != m.1.edge_follows_inflation).then(|| {
                format!(
                    "mesh.edge_follows_inflation = {} in {old_name}, {} here",
                    m.0.edge_follows_inflation, m.1.edge_follows_inflation
                )
            })
        })
        .or_else(|| num("indent.tip_radius", i.0.tip_radius, i.1.tip_radius))
        .or_else(|| num("indent.tip_penalty", i.0.tip_penalty, i.1.tip_penalty))
        .or_else(|| num("imperfection.amplitude", imp.0.amplitude, imp.1.amplitude))
        .or_else(|| num("imperfection.m", imp.0.m as f64, imp.1.m as f64))
        .or_else(|| num("imperfection.centre", imp.0.centre, imp.1.centre))
        .or_else(|| num("imperfection.width", imp.0.width, imp.1.width))
        .or_else(|| {
            (old.symmetry.sectors >= 2 || new.symmetry.sectors >= 2).then(|| {
                format!(
                    "symmetry.sectors = {} in {old_name}, {} here: only whole-shell runs carry between meshes",
                    old.symmetry.sectors, new.symmetry.sectors
                )
            })
        });
    found.map(|d| format!("{d} (a state carries only between meshes of the same shell: [shell], mesh geometry, cap_angle and edge, the indenter and the imperfection must agree)"))
}

/// What carrying did.
#[derive(Clone, Debug)]
pub struct Carried {
    /// the checkpoint of the new configuration, its last state solved on the new mesh
    pub checkpoint: Checkpoint,
    /// nodes of the old and the new mesh
    pub nodes: (usize, usize),
    /// where the new mesh's points lay in the old one
    pub transfer: TransferReport,
}

/// Carries the last state of the run `old` (its checkpoint; named `old_name` in messages)
/// onto the mesh of `cfg` and solves it there at the same depth (module documentation).
/// Refused with one line where the shells differ, the old run has no loaded state, or its
/// depth lies beyond `cfg`'s `[indent] depth`; a solve that ends at no stable equilibrium
/// is a [`RunError::Solver`].
pub fn carry(
    old: &Checkpoint,
    cfg: &SimConfig,
    old_name: &str,
    observer: &mut dyn FnMut(Progress<'_>),
) -> Result<Carried, RunError> {
    cfg.validate()?;
    if let Some(why) = shell_difference(&old.config, cfg, old_name) {
        return Err(RunError::Checkpoint(why));
    }
    let last = old
        .steps
        .last()
        .filter(|s| s.step > 0)
        .ok_or_else(|| {
            RunError::Checkpoint(format!(
                "{old_name} holds no loaded state (only the inflation): run it to a depth first"
            ))
        })?
        .clone();
    if last.depth > cfg.indent.depth * (1.0 + DEPTH_SLACK) {
        return Err(RunError::Checkpoint(format!(
            "the state of {old_name} lies at δ = {:.6e} m, beyond [indent] depth = {:.6e} m: raise depth",
            last.depth, cfg.indent.depth
        )));
    }
    let (old_model, _, _) = build_model(&old.config)?;
    if old.x.len() != old_model.ndof() {
        return Err(RunError::Checkpoint(format!(
            "the state of {old_name} has {} values, its mesh {}",
            old.x.len(),
            old_model.ndof()
        )));
    }
    let (mut model, pole, mut x) = build_model(cfg)?;
    observer(Progress::Setup {
        nodes: model.n_nodes(),
        dofs: model.ndof(),
    });
    let pole_z = 3 * pole + 2;
    let mut newton = Newton::new(&model).map_err(RunError::Linear)?;
    // the new mesh's own inflated state: δ is measured from its pole (the meshes' inflated
    // poles differ by their discretization error, which is no small part of a load step's δ)
    let first = inflate(
        cfg,
        &mut model,
        &mut newton,
        &newton_options(cfg),
        pole,
        &mut x,
    )?;
    observer(Progress::Solve {
        step: 0,
        depth: 0.0,
        kind: INFLATION,
        stats: first.stats,
        lowest_eigenvalue: None,
    });
    let z0 = x[pole_z];
    let volume = first.volume;
    let transfer = carry_state(&old_model, &old.x, &model, &mut x);
    let nodes = (old_model.n_nodes(), model.n_nodes());
    drop(old_model);
    let depth = last.depth;
    if cfg.indent.tip_radius == 0.0 {
        model.fixed[pole_z] = true;
        x[pole_z] = z0 - depth;
    } else {
        model.tip = Some(crate::model::Tip {
            centre: [0.0, 0.0, z0 + cfg.indent.tip_radius - depth],
            radius: cfg.indent.tip_radius,
            stiffness: cfg.indent.tip_penalty * cfg.shell.young * cfg.shell.thickness,
        });
    }
    let thickness = cfg.shell.thickness;
    let opts = newton_options(cfg);
    let developed =
        old.onset.is_some() && last.wrinkle_amplitude > WRINKLED_RTOL_AMPLITUDE * thickness;
    let opts = NewtonOptions {
        rtol: if developed {
            opts.rtol.max(cfg.solver.wrinkled_rtol)
        } else {
            opts.rtol
        },
        ..opts
    };
    let mut cut = DescentContinuation::new(cfg.solver.max_continuations);
    let mut solves = 0;
    let st = loop {
        let pin = (cfg.solver.phase_pinning
            && old.onset.is_some()
            && last.wrinkle_m.is_some()
            && last.wrinkle_amplitude > PIN_AMPLITUDE * thickness)
            .then(|| PhasePin::at(&model, &x))
            .flatten();
        let st = newton.solve_pinned(&model, &mut x, &opts, pin.as_ref());
        solves += 1;
        let kept = cut.keep(&st, depth, &x);
        observer(Progress::Solve {
            step: last.step,
            depth,
            kind: if kept { CONTINUED } else { CARRIED },
            stats: st,
            lowest_eigenvalue: None,
        });
        if kept {
            cut.take();
            continue;
        }
        break cut.finish(st);
    };
    if !st.at_stable_equilibrium() {
        return Err(RunError::Solver {
            step: last.step,
            depth,
            stats: Box::new(st),
            lowest_eigenvalue: None,
        });
    }
    let reference = InflatedReference::new(cfg, volume);
    let force = indenter_force(&model, &x, newton.gradient(), pole);
    let r = step_result(&model, &x, force, last.step, depth, st, solves, &reference);
    let mut steps = old.steps.clone();
    steps.pop();
    steps[0] = first;
    steps.push(r);
    let checkpoint = Checkpoint {
        config: cfg.clone(),
        steps,
        z_inflated: z0,
        x,
        x_prev: None,
        onset: old.onset.clone(),
    };
    if let Some(result) = checkpoint.steps.last() {
        observer(Progress::Step {
            result,
            model: &model,
            checkpoint: &checkpoint,
        });
    }
    Ok(Carried {
        checkpoint,
        nodes,
        transfer,
    })
}

/// The kind of the inflation solve on the new mesh ([`Progress::Solve`]).
pub const INFLATION: &str = "inflation on the new mesh";

/// The kind of the solve of a carried state ([`Progress::Solve`]).
pub const CARRIED: &str = "carried from another mesh";
