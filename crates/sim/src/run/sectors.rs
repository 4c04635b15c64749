//! The loading path on one sector of an m-fold symmetric shell (`[symmetry] sectors = m`):
//! m is imposed. The shell is meshed with [`crate::mesh::Mesh::cap_cyclic`] (the
//! configuration's sizing with each ring's node count rounded to a multiple of m) and only
//! one sector's DOFs are solved ([`CyclicModel`]); the whole shell's state is the sector's
//! rotated copies, so the deflection contains only the azimuthal numbers 0, m, 2m, 3m …
//! (a change of m along the path can only be to another multiple of m).
//!
//! The protocol is that of [`super::run`] for a point indenter, with these differences:
//!
//! * the symmetry is broken on purpose, not by an eigenvalue crossing: while no state has
//!   wrinkled, the predictor of every step carries the seed `A cos(mφ) sin²(π(s − s_I)/(s_O −
//!   s_I))` ([`crate::seeding::seed`], A = `stability.switch_amplitude` t) on the annulus
//!   (0.5 L_I, 1.2 L_O) of the tension field at the step's depth; below the onset the solve
//!   returns to the axisymmetric state, beyond it the pattern grows;
//! * the run's onset ([`Onset`], method `"sector seed"`) is the first state whose azimuthal
//!   envelope exceeds [`WRINKLED`] t above the inflated state's (the mesh's imprint): the
//!   depth where the seeded m-pattern persists, bracketed by the last axisymmetric state;
//! * "stable" certifies the sector's reduced Hessian only (stable against perturbations with
//!   the imposed symmetry); a state that is an unstable equilibrium of the sector is left
//!   along the reduced Hessian's lowest mode (± the seed amplitude), as in
//!   [`crate::pure_m`];
//! * no phase pinning (the rotation of the pattern stays a soft mode of the sector).
//!
//! The indenter is the point indenter (the pole node prescribed, `F = −∂E/∂z_pole`) or, with
//! `indent.tip_radius = a > 0`, the rigid spherical tip of the whole-shell run (module
//! [`crate::contact`]; centre at `z_pole,inflated + a − δ`, pole free, `F` the total contact
//! force). The tip's penalty is axisymmetric, so a node orbit contributes orbit size × a
//! master's term ([`CyclicModel`]). The first step's tangent predictor is the point load's
//! (pole held at the tip's lowest point), a good guess while the contact zone is small.
//!
//! The records ([`StepResult`]), checkpoints and the observer's model are those of the whole
//! shell (`CyclicModel::full`, the expanded state), so `simulate` writes `wrinkles.csv`,
//! the profiles and the VTU files as for a whole-shell run.

use super::descent_continuation::{DescentContinuation, CONTINUATION, CONTINUED};
use super::load_stepping::LoadStepping;
use super::predictor::first_step_tangent;
use super::setup::{newton_options, step_result};
use super::{Checkpoint, InflatedReference, Progress, RunError, RunResult, StepResult};
use crate::config::SimConfig;
use crate::contact::Tip;
use crate::cyclic_symmetry::CyclicModel;
use crate::pure_m::{leave_along_sector_mode, sector_model};
use crate::seeding::seed;
use crate::solver::{EnergyProblem, Newton, NewtonStats, NewtonStatus};
use crate::stability::Onset;
use crate::wrinkle_mesh::expected;

/// Envelope above the imprint, in thicknesses, from which a sector state counts as wrinkled.
pub const WRINKLED: f64 = 0.05;

/// Runs inflation and indentation on one sector (`cfg.symmetry.sectors` ≥ 2); `resume`
/// continues from a checkpoint of the same configuration (its state is the whole shell's).
pub fn run_sectors(
    cfg: &SimConfig,
    resume: Option<Checkpoint>,
    observer: &mut dyn FnMut(Progress<'_>),
) -> Result<RunResult, RunError> {
    cfg.validate()?;
    let m = cfg.symmetry.sectors;
    let (mut c, pole, mut q) = sector_model(cfg, m).map_err(RunError::Linear)?;
    observer(Progress::Setup {
        nodes: c.n_nodes(),
        dofs: c.ndof(),
    });
    let opts = newton_options(cfg);
    let t = cfg.shell.thickness;
    let pz = 3 * c.reduced_node(pole) + 2;
    let mut steps: Vec<StepResult>;
    let mut onset: Option<Onset> = None;
    let mut q_prev: Option<Vec<f64>> = None;
    let z0;
    if let Some(ck) = resume {
        if !cfg.continues(&ck.config) {
            return Err(RunError::Checkpoint(
                "configuration differs (only [indent] depth and steps and the [solver] controls may change on resume)".into(),
            ));
        }
        if ck.x.len() != c.full.ndof() {
            return Err(RunError::Checkpoint(format!(
                "state has {} values, the sector mesh's whole shell {}",
                ck.x.len(),
                c.full.ndof()
            )));
        }
        q = c.restrict(&ck.x);
        q_prev = ck.x_prev.as_ref().map(|x| c.restrict(x));
        steps = ck.steps;
        super::respacing::respace(&mut steps, cfg.indent.depth, cfg.indent.steps)?;
        onset = ck.onset;
        z0 = ck.z_inflated;
    } else {
        let mut newton = Newton::new(&c).map_err(RunError::Linear)?;
        let st = newton.solve(&c, &mut q, &opts);
        if !st.at_stable_equilibrium() {
            return Err(RunError::Solver {
                step: 0,
                depth: 0.0,
                stats: Box::new(st),
                lowest_eigenvalue: None,
            });
        }
        let force = c.axial_force(newton.gradient(), pole);
        let x = c.expand(&q);
        let reference = InflatedReference::new(cfg, f64::NAN);
        steps = vec![step_result(&c.full, &x, force, 0, 0.0, st, 1, &reference)];
        z0 = q[pz];
        let ck = checkpoint(cfg, &steps, z0, x, None, &None);
        report(observer, &c, &ck);
    }
    // the point indenter's constraint; with a tip it serves only the first step's tangent
    c.full.fixed[3 * pole + 2] = true;
    c.refresh_constraints();
    let mut newton = Newton::new(&c).map_err(RunError::Linear)?;
    let tip_radius = cfg.indent.tip_radius;
    let reference =
        InflatedReference::new(cfg, steps.first().map(|s| s.volume).unwrap_or(f64::NAN));
    let imprint = steps.first().map(|s| s.wrinkle_amplitude).unwrap_or(0.0);
    let n_steps = cfg.indent.steps;
    let target = |k: usize| cfg.indent.depth * k as f64 / n_steps as f64;
    let first = super::continuation::first_load_step(cfg, &steps);
    // tangent predictor for the first indentation step (no history for the secant yet)
    let tangent = if q_prev.is_none() {
        first_step_tangent(&c, &mut newton, &q, pz, 1e-3 * cfg.mesh.h_min)
    } else {
        None
    };
    if tip_radius > 0.0 {
        // the tip carries the load: the pole is free
        c.full.fixed[3 * pole + 2] = false;
        c.refresh_constraints();
        newton = Newton::new(&c).map_err(RunError::Linear)?;
    }
    let seed_amplitude = cfg.stability.switch_amplitude * t;
    let mut stepping = LoadStepping::default();
    let mut inc_hint = f64::INFINITY;
    for k in first..=n_steps {
        let d_goal = target(k);
        let step_len = d_goal - target(k - 1);
        let mut d_done = steps.last().map(|s| s.depth).unwrap_or(0.0);
        let mut inc = (d_goal - d_done).min(inc_hint);
        let (mut solves, mut halvings) = (0, 0);
        // a solve cut by max_iter: the next attempt goes on from its last iterate
        let mut cut = DescentContinuation::new(cfg.solver.max_continuations);
        while d_done < d_goal - 1e-15 * d_goal {
            let continued = cut.take();
            let resumed = continued.is_some();
            let d = (d_done + inc).min(d_goal);
            let d_try = match &continued {
                Some((d, _)) => *d,
                None if d_goal - d <= 1e-9 * step_len => d_goal,
                None => d,
            };
            let mut trial = continued.map(|c| c.1).unwrap_or_else(|| q.clone());
            if resumed {
                // the cut solve's last iterate, already at d_try: no predictor, no seed
            } else if let (None, Some(tg)) = (&q_prev, &tangent) {
                for dof in 0..trial.len() {
                    if !c.fixed[dof] {
                        trial[dof] += (d_try - d_done) * tg[dof];
                    }
                }
            }
            if let (false, Some(qp), Some(pd)) = (resumed, &q_prev, steps.len().checked_sub(2)) {
                // secant predictor from the last two converged states
                let span = d_done - steps[pd].depth;
                if span > 0.0 {
                    let a = (d_try - d_done) / span;
                    for dof in 0..trial.len() {
                        if !c.fixed[dof] {
                            trial[dof] += a * (q[dof] - qp[dof]);
                        }
                    }
                }
            }
            // the pole at the indenter's lowest point (prescribed for the point indenter, a
            // predictor with a tip)
            if tip_radius == 0.0 || !resumed {
                trial[pz] = z0 - d_try;
            }
            c.full.tip = tip_at(cfg, z0, d_try);
            if let (Some(tip), false) = (&c.full.tip, resumed) {
                // master nodes are their own images: the reduced positions are the full ones
                tip.push_out(&mut trial, c.n_nodes(), &c.fixed);
            }
            let seeded = onset.is_none() && !resumed;
            if seeded {
                if let Some(zone) = seed_zone(cfg, d_try) {
                    let x = seed(&c.full, &c.expand(&trial), m, seed_amplitude, zone);
                    trial = c.restrict(&x);
                }
            }
            let mut st = newton.solve(&c, &mut trial, &opts);
            solves += 1;
            let solve = |observer: &mut dyn FnMut(Progress<'_>), kind, stats| {
                observer(Progress::Solve {
                    step: k,
                    depth: d_try,
                    kind,
                    stats,
                    lowest_eigenvalue: None,
                })
            };
            if cut.keep(&st, d_try, &trial) {
                // not an equilibrium: neither recorded nor switched from, the descent goes on
                solve(observer, CONTINUED, st);
                let whole = c.expand(&trial);
                let extrapolation = cfg
                    .solver
                    .extrapolate_cuts
                    .then(|| cut.extrapolate(&c))
                    .flatten();
                observer(Progress::Cut {
                    step: k,
                    depth: d_try,
                    cut: cut.kept(),
                    model: &c.full,
                    x: &whole,
                    extrapolation,
                });
                continue;
            }
            st = cut.finish(st);
            let kind = cut
                .refusal()
                .unwrap_or(if resumed { CONTINUATION } else { "step" });
            solve(observer, kind, st);
            let mut switched = false;
            if !st.stable && matches!(st.status, NewtonStatus::Converged | NewtonStatus::Stagnated)
            {
                let (left, _) = leave_along_sector_mode(
                    &c,
                    &mut newton,
                    &trial,
                    seed_amplitude,
                    &opts,
                    &mut |_, sy: &NewtonStats| solve(observer, "switch", *sy),
                );
                solves += 1;
                if let Some((y, sy)) = left {
                    (trial, st, switched) = (y, sy, true);
                }
            }
            if !st.at_stable_equilibrium() {
                halvings += 1;
                inc *= 0.5;
                stepping.failed();
                if halvings > cfg.solver.max_halvings {
                    return Err(RunError::Solver {
                        step: k,
                        depth: d_done,
                        stats: Box::new(st),
                        lowest_eigenvalue: None,
                    });
                }
                continue;
            }
            // the newton gradient is that of the final state unless a switch moved it
            let x = c.expand(&trial);
            let force = match &c.full.tip {
                Some(tip) => tip.force(&x),
                None if switched => {
                    let mut g = vec![0.0; c.ndof()];
                    let mut h = vec![0.0; c.pattern.nnz()];
                    c.assemble(&trial, &mut g, &mut h);
                    c.axial_force(&g, pole)
                }
                None => c.axial_force(newton.gradient(), pole),
            };
            let mut r = step_result(&c.full, &x, force, k, d_try, st, solves, &reference);
            r.switched = switched;
            if onset.is_none() && r.wrinkle_amplitude - imprint > WRINKLED * t {
                let below = steps.last().map(|s| s.depth).unwrap_or(0.0);
                onset = Some(Onset {
                    depth: d_try,
                    stable_depth: below,
                    stable_eigenvalue: None,
                    stable_critical_eigenvalue: None,
                    beyond_depth: d_try,
                    beyond_eigenvalue: None,
                    m: r.wrinkle_m,
                    method: "sector seed".into(),
                    switched: false,
                });
            }
            let used = d_try - d_done;
            let least = step_len / f64::powi(2.0, cfg.solver.max_halvings as i32);
            if used > 1e-6 * step_len {
                inc_hint = stepping.next_increment(&r.stats, used, step_len).max(least);
                inc = inc_hint;
            }
            d_done = d_try;
            q_prev = Some(std::mem::replace(&mut q, trial));
            steps.push(r);
            if d_done >= d_goal - 1e-15 * d_goal {
                let xp = q_prev.as_ref().map(|p| c.expand(p));
                let ck = checkpoint(cfg, &steps, z0, x, xp, &onset);
                report(observer, &c, &ck);
            }
        }
    }
    let x = c.expand(&q);
    let xp = q_prev.as_ref().map(|p| c.expand(p));
    let ck = checkpoint(cfg, &steps, z0, x.clone(), xp, &onset);
    Ok(RunResult {
        steps,
        model: c.full,
        x,
        checkpoint: ck,
        onset,
    })
}

/// The rigid spherical tip of `cfg` (None for the point indenter, `indent.tip_radius = 0`)
/// at depth `depth` \[m\]: centre on the axis at `z_inflated + a − depth`, penalty
/// `indent.tip_penalty` E t per node, as in the whole-shell run.
pub fn tip_at(cfg: &SimConfig, z_inflated: f64, depth: f64) -> Option<Tip> {
    let a = cfg.indent.tip_radius;
    (a > 0.0).then_some(Tip {
        centre: [0.0, 0.0, z_inflated + a - depth],
        radius: a,
        stiffness: cfg.indent.tip_penalty * cfg.shell.young * cfg.shell.thickness,
    })
}

/// The seed's annulus (0.5 L_I, 1.2 L_O) of the tension field at depth `depth` \[m\] (None
/// below its onset), kept inside 0.9 of the cap's edge.
fn seed_zone(cfg: &SimConfig, depth: f64) -> Option<(f64, f64)> {
    let mut at = cfg.clone();
    at.indent.depth = depth;
    let e = expected(&at)?;
    let edge = cfg.shell.radius * cfg.mesh.cap_angle;
    Some((0.5 * e.l_inner, (1.2 * e.l_outer).min(0.9 * edge)))
}

fn checkpoint(
    cfg: &SimConfig,
    steps: &[StepResult],
    z_inflated: f64,
    x: Vec<f64>,
    x_prev: Option<Vec<f64>>,
    onset: &Option<Onset>,
) -> Checkpoint {
    Checkpoint {
        config: cfg.clone(),
        steps: steps.to_vec(),
        z_inflated,
        x,
        x_prev,
        onset: onset.clone(),
    }
}

fn report(observer: &mut dyn FnMut(Progress<'_>), c: &CyclicModel, ck: &Checkpoint) {
    observer(Progress::Step {
        result: &ck.steps[ck.steps.len() - 1],
        model: &c.full,
        checkpoint: ck,
    });
}
