//! Pure-m wrinkled states by imposed cyclic symmetry, loaded from the undeformed shell
//! (issue 10, item 4: the energy against the wrinkle number).
//!
//! On full-shell meshes, equilibria seeded with a wrinkle number m relax into mixed patterns
//! (another m on every circle). Here m is *imposed*: the shell of a [`SimConfig`] is meshed
//! with m-fold symmetry ([`Mesh::cap_cyclic`], the configuration's sizing with each ring's
//! count rounded to a multiple of m), reduced to one sector ([`CyclicModel`]: only patterns
//! with azimuthal numbers that are multiples of m exist there), inflated and indented at the
//! pole step by step like [`crate::run`], with the seed pattern
//! `A cos(mφ) sin²(π(s − s_I)/(s_O − s_I))` ([`crate::seeding::seed`], zone from the
//! tension-field L_I, L_O at the final depth) added to the predictor of every step while the
//! state is still axisymmetric. At each recorded depth: the energies apart, the force, the
//! wrinkled zone (hoop and envelope definitions, [`crate::wrinkles::measure`]), the energy of
//! the axisymmetric reference of the same mesh and depth ([`axisymmetric_reference`]: the
//! minimum over the rings' axisymmetric motions, defined for every m and depth; E − E_axisym
//! cancels the part of the discretization error that differs between the meshes of
//! different m), and the
//! stability of the pure-m state
//! on the *whole* shell ([`CyclicModel::full_stability`]).
//!
//! The energy compared between m is the total potential at the prescribed depth,
//! `E = W_stretch + W_bend − pV` (the point indenter does no work at fixed δ).

use crate::axisymmetric_reference::axisymmetric_reference;
use crate::config::{EdgeCondition, SimConfig};
use crate::cyclic_symmetry::{CyclicModel, FullStability};
use crate::mesh::{Mesh, Sizing};
use crate::model::ShellModel;
use crate::run::{inflation_radius_change, newton_options, InflatedReference};
use crate::seeding::seed;
use crate::shell::Material;
use crate::solver::{EnergyProblem, Newton, NewtonOptions, NewtonStats, NewtonStatus};
use crate::wrinkles::{measure, Measures, RingProfile};
use shellindent_theory::Scales;

/// The sector model of a configuration with `m` sectors, the pole node and the initial guess
/// (reduced), with the boundary conditions of [`crate::run::build_model`] for a cap.
pub fn sector_model(cfg: &SimConfig, m: usize) -> Result<(CyclicModel, usize, Vec<f64>), String> {
    if m < 2 {
        return Err(format!("symmetry.sectors = {m}: expected m >= 2"));
    }
    // the configuration's [symmetry] rules decide what a sector run accepts
    let mut with_m = cfg.clone();
    with_m.symmetry.sectors = m;
    with_m.validate().map_err(|e| e.to_string())?;
    let mc = &cfg.mesh;
    let s = &cfg.shell;
    let mat = Material {
        young: s.young,
        poisson: s.poisson,
        thickness: s.thickness,
    };
    let sizing = Sizing {
        h_min: mc.h_min,
        h_max: mc.h_max,
        r_fine: mc.r_fine,
        growth: mc.growth,
    };
    let wrinkle = crate::wrinkle_mesh::wrinkle_sizing(cfg);
    let size: &dyn crate::mesh::SizeFunction = match &wrinkle {
        Some((w, _)) => w,
        None => &sizing,
    };
    let mesh = Mesh::cap_cyclic(s.radius, mc.cap_angle, size, 0, m);
    let pole = mesh.rings[0][0];
    let mut model = ShellModel::new(mesh, mat, s.pressure);
    let e = model.mesh.edge_ring();
    match mc.edge {
        EdgeCondition::Clamped => model.clamp_ring(e),
        EdgeCondition::Pinned => model.pin_ring(e),
        EdgeCondition::Free => {}
    }
    model.fixed[3 * pole] = true;
    model.fixed[3 * pole + 1] = true;
    let mut x = model.x_ref.clone();
    if mc.edge_follows_inflation || mc.edge == EdgeCondition::Free {
        let eps = inflation_radius_change(&mat, s.radius, s.pressure) / s.radius;
        for v in x.iter_mut().take(3 * model.n_nodes()) {
            *v *= 1.0 + eps;
        }
    }
    let c = CyclicModel::new(model, m)?;
    let q = c.restrict(&x);
    Ok((c, pole, q))
}

/// Refuses a rigid tip where only the point indenter is implemented (`what` names the
/// computation): the pure-m loading and the axisymmetric reference prescribe the pole.
pub(crate) fn point_indenter_only(cfg: &SimConfig, what: &str) -> Result<(), String> {
    if cfg.indent.tip_radius != 0.0 {
        return Err(format!(
            "indent.tip_radius = {}: {what} uses the point indenter (expected 0; a sector run of `simulate` takes a tip)",
            cfg.indent.tip_radius
        ));
    }
    Ok(())
}

/// One recorded pure-m state.
#[derive(Clone, Debug)]
pub struct PureMState {
    /// imposed m
    pub m: usize,
    /// dimensionless depth Δ ([`Scales::depth_to_dimensionless`])
    pub delta: f64,
    /// δ \[m\]
    pub depth: f64,
    /// stretching, bending energies and the gas term −pV \[J\]
    pub energies: (f64, f64, f64),
    /// total potential E = W − pV \[J\]
    pub total: f64,
    /// E of the axisymmetric reference of the same mesh and depth \[J\]
    /// ([`crate::axisymmetric_reference`]: the minimum over the rings' axisymmetric motions)
    pub axisymmetric_total: f64,
    /// its stretching, bending and gas (−pV) energies \[J\]
    pub axisymmetric_energies: (f64, f64, f64),
    /// the indenter force \[N\]
    pub force: f64,
    /// the measurements on the whole mesh
    pub measures: Measures,
    /// the per-ring profile of the whole mesh (mean, envelope, crest, trough, hoop stress)
    pub profile: Vec<RingProfile>,
    /// Newton statistics of the last solve
    pub stats: NewtonStats,
    /// stability on the whole shell (None: not checked)
    pub full: Option<FullStability>,
    /// Newton iterations of the loading so far
    pub iterations: usize,
    /// sector nodes and whole-mesh nodes
    pub nodes: (usize, usize),
}

/// Options of [`load_pure_m`].
#[derive(Clone, Copy, Debug)]
pub struct PureMOptions {
    /// seed amplitude in thicknesses
    pub seed_amplitude_t: f64,
    /// factorize the whole shell's Hessian at each recorded state
    pub full_check: bool,
    /// and where it is not positive definite, its lowest eigenpair (Lanczos)
    pub full_eigen: bool,
}

/// Half the largest spread over a ring of the distance from the sphere centre, on the
/// rings of the annulus `zone` of geodesic distances: the non-axisymmetric amplitude \[m\]
/// (with the mesh's own imprint, measured at inflation and subtracted by the caller).
fn ring_spread(model: &ShellModel, x: &[f64], zone: (f64, f64)) -> f64 {
    let mut a: f64 = 0.0;
    for (k, ring) in model.mesh.rings.iter().enumerate() {
        let sk = model.mesh.ring_s[k];
        if ring.len() < 2 || sk < zone.0 || sk > zone.1 {
            continue;
        }
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for &i in ring {
            let r = (x[3 * i].powi(2) + x[3 * i + 1].powi(2) + x[3 * i + 2].powi(2)).sqrt();
            lo = lo.min(r);
            hi = hi.max(r);
        }
        a = a.max(0.5 * (hi - lo));
    }
    a
}

/// Loads the sector of `m` from the undeformed shell to the configured depth, recording
/// the states at the dimensionless depths `record` (each ≤ the final Δ; they become step
/// ends). `progress` receives one line per load step.
pub fn load_pure_m(
    cfg: &SimConfig,
    m: usize,
    record: &[f64],
    opts: PureMOptions,
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<PureMState>, String> {
    point_indenter_only(cfg, "pure-m loading")?;
    let (mut c, pole, mut q) = sector_model(cfg, m)?;
    let sc = cfg.shell.scales().map_err(|e| e.to_string())?;
    let d_final = sc.depth_to_dimensionless(cfg.indent.depth);
    for &d in record {
        if !(d.is_finite() && d > 0.0 && d <= d_final * (1.0 + 1e-9)) {
            return Err(format!(
                "record depth Δ = {d}: expected a value in (0, {d_final:.4}] (the configured indent.depth)"
            ));
        }
    }
    let zone = crate::wrinkle_mesh::expected(cfg).map(|e| {
        let edge = cfg.shell.radius * cfg.mesh.cap_angle;
        (0.5 * e.l_inner, (1.2 * e.l_outer).min(0.9 * edge))
    });
    let mut opt = newton_options(cfg);
    let mut newton = Newton::new(&c)?;
    let nodes = (c.n_nodes(), c.full.n_nodes());
    // inflation
    let st = newton.solve(&c, &mut q, &opt);
    if !st.at_stable_equilibrium() {
        return Err(format!("inflation did not converge: {st:?}"));
    }
    let x = c.expand(&q);
    let reference = InflatedReference::new(cfg, c.full.volume(&x));
    let zone_or_all = zone.unwrap_or((0.0, f64::INFINITY));
    let imprint = ring_spread(&c.full, &x, zone_or_all);
    let amplitude = |c: &CyclicModel, q: &[f64]| {
        (ring_spread(&c.full, &c.expand(q), zone_or_all) - imprint).max(0.0)
    };
    let rp = c.reduced_node(pole);
    let z0 = q[3 * rp + 2];
    c.full.fixed[3 * pole + 2] = true;
    c.refresh_constraints();
    let mut newton = Newton::new(&c)?;
    let ends = step_ends(cfg, &sc, record);
    let mut out = Vec::new();
    let mut d_done = 0.0;
    let mut iterations = st.iterations;
    let mut last = st;
    let t = cfg.shell.thickness;
    for (k, &end) in ends.iter().enumerate() {
        let mut halvings = 0usize;
        while d_done < end * (1.0 - 1e-12) {
            let inc = (end - d_done) / f64::powi(2.0, halvings as i32);
            let d_try = d_done + inc;
            let mut trial = q.clone();
            trial[3 * rp + 2] = z0 - d_try;
            let spread = amplitude(&c, &q);
            let seeded = spread < 0.05 * t && zone.is_some();
            if let Some(z) = zone.filter(|_| seeded) {
                let x = seed(&c.full, &c.expand(&trial), m, opts.seed_amplitude_t * t, z);
                trial = c.restrict(&x);
            }
            opt.follow_saddle = false;
            let start = trial.clone();
            let mut st = newton.solve(&c, &mut trial, &opt);
            iterations += st.iterations;
            if !st.stable && matches!(st.status, NewtonStatus::Converged | NewtonStatus::Stagnated)
            {
                // an unstable equilibrium of the sector (a secondary bifurcation within the
                // m-symmetric states): off it along the reduced Hessian's lowest mode, ±
                let (left, its) = leave_along_sector_mode(
                    &c,
                    &mut newton,
                    &trial,
                    opts.seed_amplitude_t * t,
                    &opt,
                    &mut |sign, sy| {
                        progress(&format!(
                            "m {m}: unstable sector state at Δ {:.4}: switched along its lowest mode ({sign:+}): {:?}, stable {}",
                            sc.depth_to_dimensionless(d_try),
                            sy.status,
                            sy.stable
                        ))
                    },
                );
                iterations += its;
                if let Some((y, sy)) = left {
                    trial = y;
                    st = sy;
                }
                if !st.at_stable_equilibrium() {
                    trial = start;
                }
            }
            if st.at_stable_equilibrium() {
                q = trial;
                d_done = d_try;
                last = st;
                let a = amplitude(&c, &q);
                progress(&format!(
                    "m {m}: step {}/{} Δ {:.4}, {} its ({} shifts), amplitude {:.3} t{}",
                    k + 1,
                    ends.len(),
                    sc.depth_to_dimensionless(d_done),
                    st.iterations,
                    st.shifts,
                    a / t,
                    if seeded { ", seeded" } else { "" }
                ));
                halvings = 0;
            } else {
                halvings += 1;
                if halvings > cfg.solver.max_halvings {
                    return Err(format!(
                        "m {m}: no stable state at δ = {d_try:.6e} m after {} halvings: {st:?}",
                        cfg.solver.max_halvings
                    ));
                }
            }
        }
        let delta = sc.depth_to_dimensionless(end);
        if !record
            .iter()
            .any(|&r| (sc.depth_to_si(r) - end).abs() < 1e-9 * end)
        {
            continue;
        }
        // the state (its axisymmetric reference after the loading)
        let x = c.expand(&q);
        let (measures, profile) = measure(
            &c.full,
            &x,
            reference.strain,
            reference.lift,
            reference.volume,
        );
        let mut g = vec![0.0; c.ndof()];
        let mut h = vec![0.0; c.pattern.nnz()];
        let (total, _) = c.assemble(&q, &mut g, &mut h);
        let force = c.axial_force(&g, pole);
        let stats = last;
        let full = if opts.full_check {
            Some(c.full_stability(&q, opts.full_eigen)?)
        } else {
            None
        };
        out.push(PureMState {
            m,
            delta,
            depth: end,
            energies: c.energies(&q),
            total,
            axisymmetric_total: f64::NAN,
            axisymmetric_energies: (f64::NAN, f64::NAN, f64::NAN),
            force,
            measures,
            profile,
            stats,
            full,
            iterations,
            nodes,
        });
    }
    let refs = axisymmetric_reference(cfg, m, record, progress)?;
    for st in out.iter_mut() {
        if let Some(r) = refs
            .iter()
            .find(|r| (r.delta - st.delta).abs() < 1e-9 * st.delta)
        {
            st.axisymmetric_total = r.total;
            st.axisymmetric_energies = r.energies;
        }
    }
    Ok(out)
}

/// The lowest eigenvector of the reduced Hessian at `q` (metric: the lumped metric summed
/// over each orbit), scaled to a largest coordinate entry of 1; None if the solve fails.
fn sector_mode(c: &CyclicModel, newton: &mut Newton, q: &[f64]) -> Option<Vec<f64>> {
    let n = c.ndof();
    let (mut g, mut h) = (vec![0.0; n], vec![0.0; c.pattern.nnz()]);
    c.assemble(q, &mut g, &mut h);
    let metric = c.lumped_metric();
    let opts = crate::modes::EigenOptions {
        count: 1,
        ..Default::default()
    };
    let ep = crate::modes::lowest_eigenpairs(c, &mut newton.fact, &h, &metric, &opts).ok()?;
    let v = ep.vectors.into_iter().next()?;
    let nr = c.n_nodes();
    let top = v[..3 * nr].iter().fold(0.0f64, |a, b| a.max(b.abs()));
    (top > 0.0).then(|| v.iter().map(|x| x / top).collect())
}

/// Off an unstable equilibrium `q` of the sector (a secondary bifurcation within the
/// m-symmetric states): `q ± amplitude v`, v the reduced Hessian's lowest mode (largest
/// coordinate 1), each solved; the first stable state reached and its statistics, and the
/// Newton iterations spent. `report` sees each try (sign, statistics).
pub(crate) fn leave_along_sector_mode(
    c: &CyclicModel,
    newton: &mut Newton,
    q: &[f64],
    amplitude: f64,
    opt: &NewtonOptions,
    report: &mut dyn FnMut(f64, &NewtonStats),
) -> (Option<(Vec<f64>, NewtonStats)>, usize) {
    let mut iterations = 0;
    let Some(v) = sector_mode(c, newton, q) else {
        return (None, 0);
    };
    for sign in [1.0, -1.0] {
        let mut y = q.to_vec();
        for d in 0..y.len() {
            y[d] += sign * amplitude * v[d];
        }
        let sy = newton.solve(c, &mut y, opt);
        iterations += sy.iterations;
        report(sign, &sy);
        if sy.at_stable_equilibrium() {
            return (Some((y, sy)), iterations);
        }
    }
    (None, iterations)
}

/// The depths (m) where a load step ends: the configuration's uniform steps and the
/// dimensionless depths `record` to be recorded, in order, without repeats.
pub(crate) fn step_ends(cfg: &SimConfig, sc: &Scales, record: &[f64]) -> Vec<f64> {
    let mut ends: Vec<f64> = (1..=cfg.indent.steps)
        .map(|k| cfg.indent.depth * k as f64 / cfg.indent.steps as f64)
        .collect();
    ends.extend(record.iter().map(|&d| sc.depth_to_si(d)));
    ends.sort_by(f64::total_cmp);
    ends.dedup_by(|a, b| (*a - *b).abs() < 1e-9 * cfg.indent.depth);
    ends
}
