//! The loading path: inflation at pressure `p` (ramped by halving if needed), then the
//! depth δ imposed step by step with a secant (first: tangent) predictor; the lowest
//! eigenpairs tracked, the onset bracket bisected and the branch switched along the critical
//! mode (see [`crate::stability`]).
//!
//! One file above the usual 600 lines: [`run`] is the whole-shell loading path as one state
//! machine (inflation, load steps and their halvings, cut solves continued, the onset bracket,
//! the switch, secondary bifurcations), sharing the held factor and the predictor between
//! them. Splitting it into those phases is owed (closing note of session 8); the sector run
//! (`sectors.rs`) and the pieces named above are already their own modules.

use super::descent_continuation::{DescentContinuation, CONTINUATION, CONTINUED};
use super::load_stepping::LoadStepping;
use super::mode_descent::lowest_along_mode;
use super::onset::{complete_beyond, locate_onset, stability_at};
use super::predictor::{first_step_tangent, tangent_with_held_factor, without_rotation};
use super::respacing::{ends_its_step, respace};
use super::setup::{indenter_force, newton_options, step_result};
use super::{
    build_model, Checkpoint, InflatedReference, Progress, RunError, RunResult, StepResult,
};
use crate::config::{Predictor, SimConfig};
use crate::model::ShellModel;
use crate::modes::lumped_metric;
use crate::modes::EigenOptions;
use crate::solver::{Newton, NewtonOptions, NewtonStatus, PhasePin};
use crate::stability::{
    analyse_with, eigen_worthwhile, scaled_mode, Onset, Stability, EIGEN_MAX_STEPS,
};

/// Wrinkle envelope (in units of the thickness) of the last accepted state above which the
/// next solves hold the pattern's phase (with `solver.phase_pinning`, after the onset): the
/// switch's near-axisymmetric states carry only the mesh's imprint, no phase to hold.
pub(super) const PIN_AMPLITUDE: f64 = 0.1;
/// Wrinkle envelope (in units of t) of the last accepted state from which the solves use
/// `solver.wrinkled_rtol`. Nearer the onset the branch is soft along the amplitude (its
/// stiffness vanishes at the bifurcation), and a residual of 1e-6 leaves the state off:
/// measured on the 66.5k-node τ = 52.5 mesh, the switch (0.28 t) and Δ = 4.0 (0.68 t) at
/// residuals 7e-8 / 7e-7 had F 6e-5 / 1.2e-4 and the envelope 5 % / 3 % from the solves of the
/// old rtol, while from 1 t on (2144-node dev run, Δ = 3.75…6: 1.0–1.7 t) F stays within
/// 9e-7 and at 6–7 t (66.5k nodes, Δ = 12–13) within 4e-6 (a path difference).
pub(super) const WRINKLED_RTOL_AMPLITUDE: f64 = 1.0;
/// The first shift of an unstable state's eigen-solve, in units of λ₁ (< 0) of the last
/// unstable state analysed: the onset bracket's bisection moves toward the onset, where λ₁
/// is less negative, so the shifted Hessian factorizes at once (measured on the 66.5k-node
/// τ = 52.5 mesh: λ₁ = −8.1e7, −3.4e7, −1.3e7 Pa/m at Δ = 4.0, 3.875, 3.81).
const SHIFT_BELOW_UNSTABLE: f64 = 1.5;
/// Multiples of `switch_amplitude` tried along the critical mode at an unstable state.
const SWITCH_FACTORS: [f64; 4] = [1.0, -1.0, 3.0, -3.0];

/// Runs inflation and indentation; `resume` continues from a checkpoint of the same
/// configuration. The observer sees every converged step. With `[symmetry] sectors` the
/// path is that of [`super::sectors::run_sectors`] (one sector, m imposed).
pub fn run(
    cfg: &SimConfig,
    resume: Option<Checkpoint>,
    observer: &mut dyn FnMut(Progress<'_>),
) -> Result<RunResult, RunError> {
    if cfg.symmetry.sectors >= 2 {
        cfg.validate()?;
        return super::sectors::run_sectors(cfg, resume, observer);
    }
    let (mut model, pole, mut x) = build_model(cfg)?;
    observer(Progress::Setup {
        nodes: model.n_nodes(),
        dofs: model.ndof(),
    });
    let mut newton = Newton::new(&model).map_err(RunError::Linear)?;
    let opts = newton_options(cfg);
    // the wrinkled branch: its own tolerance where that is looser (`solver.wrinkled_rtol`)
    let wrinkled_opts = NewtonOptions {
        rtol: opts.rtol.max(cfg.solver.wrinkled_rtol),
        ..opts
    };
    let use_tangent = cfg.solver.predictor == Predictor::Tangent;
    let mut steps: Vec<StepResult>;
    let mut onset_found: Option<Onset> = None;
    let z0;
    let mut x_prev: Option<Vec<f64>> = None;
    let pole_z = 3 * pole + 2;
    let point = cfg.indent.tip_radius == 0.0;
    let tip_radius = cfg.indent.tip_radius;
    let tip_stiffness = cfg.indent.tip_penalty * cfg.shell.young * cfg.shell.thickness;
    if let Some(ck) = resume {
        if !cfg.continues(&ck.config) {
            return Err(RunError::Checkpoint(
                "configuration differs (only [indent] depth and steps and the [solver] controls may change on resume)".into(),
            ));
        }
        if ck.x.len() != x.len() {
            return Err(RunError::Checkpoint(format!(
                "state has {} values, model {}",
                ck.x.len(),
                x.len()
            )));
        }
        x = ck.x;
        x_prev = ck.x_prev;
        steps = ck.steps;
        respace(&mut steps, cfg.indent.depth, cfg.indent.steps)?;
        onset_found = ck.onset;
        z0 = ck.z_inflated;
        model.fixed[pole_z] = point;
    } else {
        steps = Vec::new();
        // inflation, pressure ramped by halving if needed
        let p_full = model.pressure;
        let mut p_done = 0.0;
        let mut dp = p_full;
        let mut solves = 0;
        let mut last = None;
        let mut cut = DescentContinuation::new(cfg.solver.max_continuations);
        while p_done < p_full || solves == 0 {
            let trial_p = (p_done + dp).min(p_full);
            model.pressure = trial_p;
            let mut xt = cut.take().map(|c| c.1).unwrap_or_else(|| x.clone());
            let st = newton.solve(&model, &mut xt, &opts);
            solves += 1;
            if cut.keep(&st, trial_p, &xt) {
                // cut by max_iter: the same pressure again from its last iterate
                continue;
            }
            let st = cut.finish(st);
            if st.status.is_success() || st.at_stable_equilibrium() {
                x = xt;
                p_done = trial_p;
                last = Some(st);
                if p_full == 0.0 {
                    break;
                }
            } else {
                dp *= 0.5;
                if solves > 4 * cfg.solver.max_halvings + 4 {
                    return Err(RunError::Solver {
                        step: 0,
                        depth: 0.0,
                        stats: Box::new(st),
                        lowest_eigenvalue: None,
                    });
                }
            }
        }
        let st = last.ok_or(RunError::Linear("no inflation solve".into()))?;
        let reference = InflatedReference::new(cfg, f64::NAN);
        let r = step_result(
            &model,
            &x,
            indenter_force(&model, &x, newton.gradient(), pole),
            0,
            0.0,
            st,
            solves,
            &reference,
        );
        steps.push(r);
        let ck = checkpoint(cfg, &steps, x[pole_z], &x, &None, &None);
        report_step(observer, &model, &ck);
        z0 = x[pole_z];
        model.fixed[pole_z] = point;
    }
    // tangent predictor for the first indentation step (no history for the secant yet)
    let mut tangent = if point && x_prev.is_none() {
        first_step_tangent(&model, &mut newton, &x, pole_z, 1e-3 * cfg.mesh.h_min)
    } else {
        None
    };
    let n_steps = cfg.indent.steps;
    let target = |k: usize| cfg.indent.depth * k as f64 / n_steps as f64;
    let first = first_load_step(cfg, &steps);
    let reference =
        InflatedReference::new(cfg, steps.first().map(|s| s.volume).unwrap_or(f64::NAN));
    let sc = &cfg.stability;
    let metric = lumped_metric(&model);
    let thickness = cfg.shell.thickness;
    let switch_amplitude = sc.switch_amplitude * thickness;
    // the eigen-solves of the path (`[stability] eigenpairs`, `eigen_tolerance`)
    let eig = EigenOptions {
        count: sc.eigenpairs,
        max_steps: EIGEN_MAX_STEPS,
        tol: sc.eigen_tolerance,
        factored_at_zero: false,
        first_shift: None,
    };
    let held = EigenOptions {
        factored_at_zero: true,
        ..eig
    };
    // stability of the last state (for a fresh run: the inflated state)
    if sc.track && sc.every_step {
        if let Some(last) = steps.last_mut() {
            if last.stability.is_none() {
                let mut g = vec![0.0; x.len()];
                let mut h = vec![0.0; model.pattern.nnz()];
                model.assemble(&x, &mut g, &mut h);
                if let Ok((stab, _)) = analyse_with(&model, &mut newton.fact, &h, &metric, &eig) {
                    last.stability = Some(stab);
                }
            }
        }
    }
    // an unstable state of the axisymmetric branch seen beyond the last stable one: (δ, λ₁)
    let mut beyond: Option<(f64, f64)> = None;
    // its state, while its λ₁ is not computed (bisected on the certificate alone)
    let mut beyond_state: Option<Vec<f64>> = None;
    // the first stable state off the branch reached before the onset was bracketed by an
    // unstable state of the branch (the solver jumped onto the wrinkled branch): its depth,
    // state and record; the interval below it is bisected as the bracket above is
    let mut jumped: Option<(f64, Vec<f64>, Box<StepResult>)> = None;
    // load stepping that adapts to the Newton count (module `load_stepping`)
    let mut stepping = LoadStepping::default();
    let mut inc_hint = f64::INFINITY;
    // the first shift of the next unstable state's eigen-solve (`EigenOptions::first_shift`)
    let mut shift_hint: Option<f64> = None;
    for k in first..=n_steps {
        let d_goal = target(k);
        let mut d_done = steps.last().map(|s| s.depth).unwrap_or(0.0);
        let mut inc = (d_goal - d_done).min(inc_hint);
        let mut solves = 0;
        let mut halvings = 0;
        let mut bisections = 0;
        let mut recorded = false;
        // a solve cut by max_iter: the next attempt goes on from its last iterate
        let mut cut = DescentContinuation::new(cfg.solver.max_continuations);
        while !recorded {
            let continued = cut.take();
            // bisection of the onset bracket [last stable, first unstable state of the branch]
            let bracket = beyond.filter(|b| sc.track && onset_found.is_none() && b.0 > d_done);
            let jump_top = jumped
                .as_ref()
                .map(|j| j.0)
                .filter(|_| onset_found.is_none());
            let top = match (bracket.map(|b| b.0), jump_top) {
                (Some(a), Some(b)) => Some(a.min(b)),
                (a, b) => a.or(b),
            };
            if let (Some(db), Some(dj)) = (top, jump_top) {
                if db == dj && db - d_done <= sc.onset_resolution * db {
                    // the bracket below the jump is narrow: accept the state off the branch
                    if let Some((dj, xj, mut r)) = jumped.take() {
                        // the bracket's lower end (the last accepted state) needs its λ₁
                        if let Some(last) = steps
                            .last_mut()
                            .filter(|s| s.step > 0 && s.stability.is_none())
                        {
                            last.stability = stability_at(&model, &mut newton, &x, &metric, &eig);
                        }
                        let unstable = EigenOptions {
                            first_shift: shift_hint,
                            ..eig
                        };
                        complete_beyond(
                            &model,
                            &mut newton,
                            &metric,
                            &unstable,
                            &mut beyond,
                            &mut beyond_state,
                        );
                        // no tangent of that state held: the secant from here
                        tangent = None;
                        x_prev = Some(std::mem::replace(&mut x, xj));
                        d_done = dj;
                        r.step = k;
                        let o = locate_onset(&steps, beyond, &r);
                        steps.push(*r);
                        onset_found = Some(o);
                        if d_done < d_goal - 1e-15 * d_goal.abs().max(1e-300) {
                            continue;
                        }
                        recorded = true;
                        let ck = checkpoint(cfg, &steps, z0, &x, &x_prev, &onset_found);
                        report_step(observer, &model, &ck);
                        continue;
                    }
                }
            }
            let d_try = match (&continued, top) {
                (Some((d, _)), _) => *d,
                (None, Some(db)) if db - d_done <= sc.onset_resolution * db => db,
                (None, Some(db)) => 0.5 * (d_done + db),
                (None, None) => {
                    // snap to the target when only a rounding residue would be left
                    let d = (d_done + inc).min(d_goal);
                    if d_goal - d <= 1e-9 * (d_goal - target(k - 1)) {
                        d_goal
                    } else {
                        d
                    }
                }
            };
            let resumed = continued.is_some();
            let mut xt = continued.map(|c| c.1).unwrap_or_else(|| x.clone());
            let tangent_now = tangent.as_ref().filter(|_| use_tangent || x_prev.is_none());
            if resumed {
                // the cut solve's last iterate, already at d_try: no predictor
            } else if let Some(tg) = tangent_now {
                for d in 0..xt.len() {
                    if !model.fixed[d] {
                        xt[d] += (d_try - d_done) * tg[d];
                    }
                }
            } else if let Some(xp) = &x_prev {
                // secant predictor from the last two converged states
                let prev_d = steps.len().checked_sub(2).map(|i| steps[i].depth);
                if let Some(pd) = prev_d {
                    let span = d_done - pd;
                    if span > 0.0 {
                        let a = (d_try - d_done) / span;
                        for d in 0..xt.len() {
                            if !model.fixed[d] {
                                xt[d] += a * (x[d] - xp[d]);
                            }
                        }
                    }
                }
            }
            if point {
                xt[pole_z] = z0 - d_try;
            } else {
                model.tip = Some(crate::model::Tip {
                    centre: [0.0, 0.0, z0 + tip_radius - d_try],
                    radius: tip_radius,
                    stiffness: tip_stiffness,
                });
            }
            // before the onset follow the axisymmetric branch even where it is unstable, so
            // that the loss of stability is seen (and not stumbled over)
            let developed = onset_found.is_some()
                && steps
                    .last()
                    .is_some_and(|s| s.wrinkle_amplitude > WRINKLED_RTOL_AMPLITUDE * thickness);
            let follow = NewtonOptions {
                follow_saddle: sc.track && onset_found.is_none() && !resumed,
                ..(if developed { wrinkled_opts } else { opts })
            };
            let predictor = follow.follow_saddle.then(|| xt.clone());
            // on the wrinkled branch: the pattern's phase held at the predictor's
            let pin = (cfg.solver.phase_pinning
                && onset_found.is_some()
                && steps.last().is_some_and(|s| {
                    s.wrinkle_m.is_some() && s.wrinkle_amplitude > PIN_AMPLITUDE * thickness
                }))
            .then(|| PhasePin::at(&model, &xt))
            .flatten();
            let mut st = newton.solve_pinned(&model, &mut xt, &follow, pin.as_ref());
            solves += 1;
            if let (false, Some(p)) = (st.status.is_success(), predictor) {
                // the pure Newton steps diverged (far from any equilibrium): descend instead
                xt = p;
                st = newton.solve(&model, &mut xt, &opts);
                solves += 1;
            }
            let mut report = |kind, stats, lowest| {
                observer(Progress::Solve {
                    step: k,
                    depth: d_try,
                    kind,
                    stats,
                    lowest_eigenvalue: lowest,
                })
            };
            if cut.keep(&st, d_try, &xt) {
                // not an equilibrium: neither recorded nor analysed, the descent goes on
                report(CONTINUED, st, None);
                let extrapolation = cfg
                    .solver
                    .extrapolate_cuts
                    .then(|| cut.extrapolate(&model))
                    .flatten();
                observer(Progress::Cut {
                    step: k,
                    depth: d_try,
                    cut: cut.kept(),
                    model: &model,
                    x: &xt,
                    extrapolation,
                });
                continue;
            }
            st = cut.finish(st);
            let kind = if resumed { CONTINUATION } else { "step" };
            let mut switched = false;
            let mut stability: Option<Stability> = None;
            let mut accepted = st.at_stable_equilibrium();
            let near_equilibrium = matches!(
                st.status,
                NewtonStatus::Converged | NewtonStatus::Stagnated | NewtonStatus::MaxIterations
            );
            if accepted || !sc.track || !near_equilibrium {
                report(kind, st, None);
            }
            let step_len = d_goal - target(k - 1);
            let settled = matches!(st.status, NewtonStatus::Converged | NewtonStatus::Stagnated);
            if !accepted
                && sc.track
                && !sc.predict_onset
                && onset_found.is_none()
                && settled
                && !st.stable
                && (d_try - d_done) > sc.onset_resolution * d_try
                && bisections < 40
            {
                // the certificate says that the branch is unstable here: bisect on it alone
                // (λ₁ and the critical mode serve only at the narrowed bracket: the
                // interpolated onset and the switch)
                report(kind, st, None);
                beyond = Some((d_try, f64::NAN));
                beyond_state = Some(xt);
                bisections += 1;
                continue;
            }
            if !accepted && sc.track && near_equilibrium {
                // is this (beside) an unstable equilibrium? its lowest mode says where to go
                let mut g = vec![0.0; xt.len()];
                let mut h = vec![0.0; model.pattern.nnz()];
                model.assemble(&xt, &mut g, &mut h);
                let unstable = EigenOptions {
                    // on the branch only (a secondary instability's λ₁ is unrelated)
                    first_shift: shift_hint.filter(|_| onset_found.is_none()),
                    ..eig
                };
                let analysis = analyse_with(&model, &mut newton.fact, &h, &metric, &unstable);
                if analysis.is_err() {
                    report("step (eigen-solve failed)", st, None);
                }
                if let Ok((stab, ep)) = analysis {
                    let lowest = stab.lowest();
                    if lowest < 0.0 {
                        shift_hint = Some(SHIFT_BELOW_UNSTABLE * lowest);
                    }
                    report(kind, st, Some(lowest));
                    let on_branch = onset_found.is_none();
                    // a stagnated solve beside an unstable equilibrium is evidence of the
                    // instability at d_try too (`settled`): without it the bisection would
                    // retry the same depth (seen on a jittered ring mesh: 40 identical
                    // stagnated solves)
                    if lowest < 0.0 && on_branch && settled {
                        beyond = Some((d_try, lowest));
                        beyond_state = None;
                        // the bracket's lower end needs its λ₁ (skipped far from the
                        // predicted onset): the last accepted state is `x`
                        if let Some(last) = steps.last_mut().filter(|s| s.stability.is_none()) {
                            last.stability = stability_at(&model, &mut newton, &x, &metric, &eig);
                        }
                    }
                    let narrow = (d_try - d_done) <= sc.onset_resolution * d_try;
                    if lowest < 0.0 && on_branch && !narrow && bisections < 40 {
                        // narrow the bracket of the onset before switching
                        bisections += 1;
                        continue;
                    }
                    if lowest < 0.0 && sc.switch_branch {
                        // along the critical mode, both signs, then three times as far
                        let mut last_switch = None;
                        for factor in SWITCH_FACTORS {
                            let v = scaled_mode(&model, &ep.vectors[0], factor * switch_amplitude);
                            let mut xs = if on_branch {
                                let mut xs = xt.clone();
                                for d in 0..xs.len() {
                                    if !model.fixed[d] {
                                        xs[d] += v[d];
                                    }
                                }
                                xs
                            } else {
                                // a secondary instability: as far as the energy falls
                                lowest_along_mode(&model, &xt, &v).0
                            };
                            // the switch lands near the bifurcation, where the branch is
                            // soft: the tight tolerance
                            let st2 = newton.solve(&model, &mut xs, &opts);
                            solves += 1;
                            report("switch", st2, None);
                            last_switch = Some(st2);
                            if st2.at_stable_equilibrium() {
                                xt = xs;
                                st = st2;
                                accepted = true;
                                switched = true;
                                break;
                            }
                        }
                        if let (false, true, Some(st2)) =
                            (accepted, on_branch && narrow, last_switch)
                        {
                            // the same depth would be retried with the same outcome
                            return Err(RunError::BranchSwitch {
                                step: k,
                                depth: d_try,
                                lowest_eigenvalue: lowest,
                                tries: SWITCH_FACTORS.len(),
                                stats: Box::new(st2),
                            });
                        }
                    }
                    if !accepted {
                        stability = Some(stab);
                    }
                }
            }
            if accepted {
                // the tangent at the accepted state while the solve's factor is that of its
                // Hessian (the eigen-solves below factorize shifted matrices)
                let tangent_here = (point && use_tangent && st.stable).then(|| {
                    tangent_with_held_factor(
                        &model,
                        &mut newton,
                        &xt,
                        pole_z,
                        1e-3 * cfg.mesh.h_min,
                    )
                });
                // the eigenpairs where they serve: near the predicted onset and in its
                // bracket (or at every step if asked); elsewhere the solve's Cholesky
                // certificate says that the state is stable
                let analysed: Vec<(f64, f64)> = steps
                    .iter()
                    .filter(|s| s.step > 0)
                    .filter_map(|s| s.stability.as_ref().map(|st| (s.depth, st.lowest())))
                    .filter(|(_, l)| *l > 0.0)
                    .collect();
                // (without `predict_onset`: none at stable states of the branch; the
                // bracket's lower end is analysed once the bracket is narrow)
                let eigen = sc.every_step
                    || (onset_found.is_none()
                        && !switched
                        && sc.predict_onset
                        && (bracket.is_some()
                            || jump_top.is_some()
                            || eigen_worthwhile(&analysed, d_try, step_len)));
                if sc.track && eigen {
                    // the solve ended at a stable state: its last factor is that of H
                    let h = newton.hessian().to_vec();
                    if let Ok((stab, _)) =
                        analyse_with(&model, &mut newton.fact, &h, &metric, &held)
                    {
                        stability = Some(stab);
                    }
                }
                let mut r = step_result(
                    &model,
                    &xt,
                    indenter_force(&model, &xt, newton.gradient(), pole),
                    k,
                    d_try,
                    st,
                    solves,
                    &reference,
                );
                r.stability = stability;
                r.switched = switched;
                let left = steps.last().is_some_and(|p| r.left_branch(p, thickness));
                let narrow = (d_try - d_done) <= sc.onset_resolution * d_try;
                if left
                    && !switched
                    && sc.track
                    && onset_found.is_none()
                    && !narrow
                    && bisections < 40
                {
                    // jumped off the branch: narrow the interval below before accepting
                    if let Some(last) = steps.last_mut().filter(|s| s.stability.is_none()) {
                        last.stability = stability_at(&model, &mut newton, &x, &metric, &eig);
                    }
                    if jumped.as_ref().is_none_or(|j| d_try < j.0) {
                        jumped = Some((d_try, xt, Box::new(r)));
                    }
                    bisections += 1;
                    continue;
                }
                tangent = tangent_here.map(|mut t| {
                    if cfg.solver.phase_pinning
                        && r.wrinkle_m.is_some()
                        && r.wrinkle_amplitude > PIN_AMPLITUDE * thickness
                    {
                        without_rotation(&model, &xt, &mut t);
                    }
                    t
                });
                if onset_found.is_none() && left {
                    // the onset is located below: the bracket's lower end (the last accepted
                    // state, `x`) needs its λ₁ (without `predict_onset` not yet computed)
                    if let Some(last) = steps
                        .last_mut()
                        .filter(|s| s.step > 0 && s.stability.is_none())
                    {
                        last.stability = stability_at(&model, &mut newton, &x, &metric, &eig);
                    }
                    let unstable = EigenOptions {
                        first_shift: shift_hint,
                        ..eig
                    };
                    complete_beyond(
                        &model,
                        &mut newton,
                        &metric,
                        &unstable,
                        &mut beyond,
                        &mut beyond_state,
                    );
                }
                x_prev = Some(std::mem::replace(&mut x, xt));
                let used = d_try - d_done;
                // a sub-step of the rounding residue left below a step's target says nothing
                // about the Newton count (a run fell into 2e-18 m increments after one)
                let least = step_len / f64::powi(2.0, cfg.solver.max_halvings as i32);
                if used > 1e-6 * step_len && bracket.is_none() && jump_top.is_none() {
                    inc_hint = stepping.next_increment(&r.stats, used, step_len).max(least);
                    inc = inc_hint;
                }
                d_done = d_try;
                let onset = if onset_found.is_none() && left {
                    Some(locate_onset(&steps, beyond, &r))
                } else {
                    None
                };
                steps.push(r);
                if let Some(o) = onset {
                    onset_found = Some(o);
                }
                if d_done < d_goal - 1e-15 * d_goal.abs().max(1e-300) {
                    // intermediate sub-step: record it so the predictor stays consistent
                    continue;
                }
                recorded = true;
                let ck = checkpoint(cfg, &steps, z0, &x, &x_prev, &onset_found);
                report_step(observer, &model, &ck);
            } else {
                halvings += 1;
                inc *= 0.5;
                stepping.failed();
                if halvings > cfg.solver.max_halvings {
                    return Err(RunError::Solver {
                        step: k,
                        depth: d_done,
                        stats: Box::new(st),
                        lowest_eigenvalue: stability.map(|s| s.lowest()),
                    });
                }
            }
        }
    }
    let checkpoint = checkpoint(cfg, &steps, z0, &x, &x_prev, &onset_found);
    Ok(RunResult {
        steps,
        model,
        x,
        checkpoint,
        onset: onset_found,
    })
}

/// The run so far, as a checkpoint to resume from.
fn checkpoint(
    cfg: &SimConfig,
    steps: &[StepResult],
    z_inflated: f64,
    x: &[f64],
    x_prev: &Option<Vec<f64>>,
    onset: &Option<Onset>,
) -> Checkpoint {
    Checkpoint {
        config: cfg.clone(),
        steps: steps.to_vec(),
        z_inflated,
        x: x.to_vec(),
        x_prev: x_prev.clone(),
        onset: onset.clone(),
    }
}

/// Hand the last recorded step of `ck` to the observer, with the checkpoint.
fn report_step(observer: &mut dyn FnMut(Progress<'_>), model: &ShellModel, ck: &Checkpoint) {
    observer(Progress::Step {
        result: &ck.steps[ck.steps.len() - 1],
        model,
        checkpoint: ck,
    });
}

/// The load step a run starts with: 1, the one after the last recorded, or the last
/// recorded itself where its last state lies inside it (a resumed run re-spaced onto other
/// steps, [`super::respacing`], whose `respace` has refused states beyond the depth).
pub(super) fn first_load_step(cfg: &SimConfig, steps: &[StepResult]) -> usize {
    match steps.last().filter(|s| s.step > 0) {
        None => 1,
        Some(last) if ends_its_step(last, cfg.indent.depth, cfg.indent.steps) => last.step + 1,
        Some(last) => last.step,
    }
}
