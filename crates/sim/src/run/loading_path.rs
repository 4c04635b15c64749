//! The whole shell's loading path after the inflation: the depth δ imposed step by step, each
//! load step's attempts (depth, predictor, solve) and what their outcome leads to.
//!
//! One load step `k` goes from the last accepted depth to `δ_k = k δ / steps` in one or more
//! attempts. An attempt picks its depth (the rest of the step, the adapted increment of
//! [`super::load_stepping`], the midpoint of the onset bracket, or the cut solve's depth),
//! predicts the state there (the tangent for the first step, else the secant through the last
//! two accepted states, [`super::predictor`]), solves (following the saddle on the
//! axisymmetric branch before the onset, so that its loss of stability is seen and not
//! stumbled over; a descent where those Newton steps diverge), and then:
//!
//! * a solve cut by `max_iter` is continued from its last iterate
//!   ([`super::descent_continuation`]);
//! * an unstable state of the branch narrows the onset bracket ([`super::onset_bracket`]),
//!   and once it is narrow the run switches along the critical mode
//!   ([`super::branch_switch`]);
//! * an accepted state is recorded ([`super::recording`]);
//! * anything else halves the increment (at most `solver.max_halvings` times).
//!
//! [`LoadPath`] holds what these phases share: the model, the Newton solver (whose factor
//! the tangent and the eigen-solves reuse), the accepted states and the onset bracket.

use super::descent_continuation::{DescentContinuation, CONTINUATION, CONTINUED};
use super::load_stepping::LoadStepping;
use super::onset_bracket::OnsetBracket;
use super::setup::newton_options;
use super::{Checkpoint, InflatedReference, Progress, RunError, RunResult, StepResult};
use crate::config::{Predictor, SimConfig};
use crate::model::ShellModel;
use crate::modes::{lumped_metric, EigenOptions};
use crate::solver::{Newton, NewtonOptions, NewtonStats, NewtonStatus, PhasePin};
use crate::stability::{analyse_with, Onset, Stability, EIGEN_MAX_STEPS};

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

/// The state the phases of the whole shell's loading path share.
pub(super) struct LoadPath<'c> {
    pub(super) cfg: &'c SimConfig,
    pub(super) model: ShellModel,
    pub(super) newton: Newton,
    /// the pole node (the point indenter's)
    pub(super) pole: usize,
    /// the pole's z DOF
    pub(super) pole_z: usize,
    /// a point indenter (`indent.tip_radius` = 0)
    pub(super) point: bool,
    /// the pole's height in the inflated state
    pub(super) z0: f64,
    /// the Newton options of the run (`[solver]`)
    pub(super) opts: NewtonOptions,
    /// the wrinkled branch's: its own tolerance where that is looser (`solver.wrinkled_rtol`)
    wrinkled_opts: NewtonOptions,
    /// the lumped mass metric of the eigenproblems
    pub(super) metric: Vec<f64>,
    /// the eigen-solves of the path (`[stability] eigenpairs`, `eigen_tolerance`)
    pub(super) eig: EigenOptions,
    /// the inflated state's volume and pressure, for the records' gas energy
    pub(super) reference: InflatedReference,
    /// the accepted states, step 0 the inflated one
    pub(super) steps: Vec<StepResult>,
    /// the last accepted state and the one before it (the secant predictor's)
    pub(super) x: Vec<f64>,
    pub(super) x_prev: Option<Vec<f64>>,
    /// the tangent at the last accepted state, where held
    pub(super) tangent: Option<Vec<f64>>,
    /// the onset, once located
    pub(super) onset: Option<Onset>,
    /// the onset bracket while it is being narrowed
    pub(super) bracket: OnsetBracket,
    /// load stepping that adapts to the Newton count
    pub(super) stepping: LoadStepping,
    /// the increment it proposes for the next attempt
    pub(super) inc_hint: f64,
}

/// One load step's attempts so far.
pub(super) struct LoadStep {
    /// the step's number
    pub(super) k: usize,
    /// its target depth `k δ / steps`
    pub(super) d_goal: f64,
    /// its length `δ / steps`
    pub(super) step_len: f64,
    /// the last accepted depth
    pub(super) d_done: f64,
    /// the next increment
    pub(super) inc: f64,
    /// Newton solves so far
    pub(super) solves: usize,
    /// increment halvings so far
    halvings: usize,
    /// bisections of the onset bracket (or of the interval below a jump) so far
    pub(super) bisections: usize,
    /// a solve cut by max_iter: the next attempt goes on from its last iterate
    cut: DescentContinuation,
}

/// The depth of load step `k` (`k δ / steps`).
fn target(cfg: &SimConfig, k: usize) -> f64 {
    cfg.indent.depth * k as f64 / cfg.indent.steps as f64
}

/// Hands a solve's outcome to the observer ([`Progress::Solve`]).
pub(super) fn report_solve(
    observer: &mut dyn FnMut(Progress<'_>),
    step: usize,
    depth: f64,
    kind: &'static str,
    stats: NewtonStats,
    lowest_eigenvalue: Option<f64>,
) {
    observer(Progress::Solve {
        step,
        depth,
        kind,
        stats,
        lowest_eigenvalue,
    })
}

impl<'c> LoadPath<'c> {
    /// The path from its last accepted state `x` (the inflated one, or a checkpoint's):
    /// `tangent` at it where known, and its eigenpairs if `stability.every_step` asks and
    /// the record has none.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn new(
        cfg: &'c SimConfig,
        model: ShellModel,
        newton: Newton,
        pole: usize,
        z0: f64,
        x: Vec<f64>,
        x_prev: Option<Vec<f64>>,
        steps: Vec<StepResult>,
        onset: Option<Onset>,
        tangent: Option<Vec<f64>>,
    ) -> Self {
        let opts = newton_options(cfg);
        let sc = &cfg.stability;
        let eig = EigenOptions {
            count: sc.eigenpairs,
            max_steps: EIGEN_MAX_STEPS,
            tol: sc.eigen_tolerance,
            factored_at_zero: false,
            first_shift: None,
        };
        let reference =
            InflatedReference::new(cfg, steps.first().map(|s| s.volume).unwrap_or(f64::NAN));
        let metric = lumped_metric(&model);
        let mut path = LoadPath {
            cfg,
            model,
            newton,
            pole,
            pole_z: 3 * pole + 2,
            point: cfg.indent.tip_radius == 0.0,
            z0,
            opts,
            wrinkled_opts: NewtonOptions {
                rtol: opts.rtol.max(cfg.solver.wrinkled_rtol),
                ..opts
            },
            metric,
            eig,
            reference,
            steps,
            x,
            x_prev,
            tangent,
            onset,
            bracket: OnsetBracket::default(),
            stepping: LoadStepping::default(),
            inc_hint: f64::INFINITY,
        };
        // stability of the last state (for a fresh run: the inflated state)
        if sc.track && sc.every_step {
            if let Some(last) = path.steps.last_mut() {
                if last.stability.is_none() {
                    let mut g = vec![0.0; path.x.len()];
                    let mut h = vec![0.0; path.model.pattern.nnz()];
                    path.model.assemble(&path.x, &mut g, &mut h);
                    if let Ok((stab, _)) = analyse_with(
                        &path.model,
                        &mut path.newton.fact,
                        &h,
                        &path.metric,
                        &path.eig,
                    ) {
                        last.stability = Some(stab);
                    }
                }
            }
        }
        path
    }

    /// The run so far, as a checkpoint to resume from.
    pub(super) fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            config: self.cfg.clone(),
            steps: self.steps.to_vec(),
            z_inflated: self.z0,
            x: self.x.to_vec(),
            x_prev: self.x_prev.clone(),
            onset: self.onset.clone(),
        }
    }

    /// The checkpoint at the end of a load step, handed to the observer with its last record.
    pub(super) fn report_recorded(&self, observer: &mut dyn FnMut(Progress<'_>)) {
        let ck = self.checkpoint();
        super::continuation::report_step(observer, &self.model, &ck);
    }

    /// The run's result.
    pub(super) fn finish(self) -> RunResult {
        let checkpoint = self.checkpoint();
        RunResult {
            steps: self.steps,
            model: self.model,
            x: self.x,
            checkpoint,
            onset: self.onset,
        }
    }

    /// Load step `k`: attempts until a state at its target depth is recorded.
    pub(super) fn load_step(
        &mut self,
        k: usize,
        observer: &mut dyn FnMut(Progress<'_>),
    ) -> Result<(), RunError> {
        let d_goal = target(self.cfg, k);
        let d_done = self.steps.last().map(|s| s.depth).unwrap_or(0.0);
        let mut step = LoadStep {
            k,
            d_goal,
            step_len: d_goal - target(self.cfg, k - 1),
            d_done,
            inc: (d_goal - d_done).min(self.inc_hint),
            solves: 0,
            halvings: 0,
            bisections: 0,
            cut: DescentContinuation::new(self.cfg.solver.max_continuations),
        };
        while !self.attempt(&mut step, observer)? {}
        Ok(())
    }

    /// One attempt of load step `s`; true once the step's target is recorded.
    fn attempt(
        &mut self,
        s: &mut LoadStep,
        observer: &mut dyn FnMut(Progress<'_>),
    ) -> Result<bool, RunError> {
        let cfg = self.cfg;
        let sc = &cfg.stability;
        let k = s.k;
        let continued = s.cut.take();
        let (bracket, jump_top) = self.bracket.tops(sc.track, self.onset.is_some(), s.d_done);
        let top = match (bracket.map(|b| b.0), jump_top) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        if let (Some(db), Some(dj)) = (top, jump_top) {
            if db == dj && db - s.d_done <= sc.onset_resolution * db {
                // the bracket below the jump is narrow: accept the state off the branch
                if let Some(jump) = self.bracket.jumped.take() {
                    return Ok(self.accept_jump(s, jump, observer));
                }
            }
        }
        let d_try = match (&continued, top) {
            (Some((d, _)), _) => *d,
            (None, Some(db)) if db - s.d_done <= sc.onset_resolution * db => db,
            (None, Some(db)) => 0.5 * (s.d_done + db),
            (None, None) => {
                // snap to the target when only a rounding residue would be left
                let d = (s.d_done + s.inc).min(s.d_goal);
                if s.d_goal - d <= 1e-9 * s.step_len {
                    s.d_goal
                } else {
                    d
                }
            }
        };
        let resumed = continued.is_some();
        let mut xt = continued.map(|c| c.1).unwrap_or_else(|| self.x.clone());
        if !resumed {
            // (a cut solve's last iterate is already at d_try: no predictor)
            self.predict(&mut xt, d_try, s.d_done);
        }
        self.impose_depth(&mut xt, d_try, resumed);
        let thickness = cfg.shell.thickness;
        // before the onset follow the axisymmetric branch even where it is unstable, so
        // that the loss of stability is seen (and not stumbled over)
        let developed = self.onset.is_some()
            && self
                .steps
                .last()
                .is_some_and(|s| s.wrinkle_amplitude > WRINKLED_RTOL_AMPLITUDE * thickness);
        let follow = NewtonOptions {
            follow_saddle: sc.track && self.onset.is_none() && !resumed,
            ..(if developed {
                self.wrinkled_opts
            } else {
                self.opts
            })
        };
        let predictor = follow.follow_saddle.then(|| xt.clone());
        // on the wrinkled branch: the pattern's phase held at the predictor's
        let pin = (cfg.solver.phase_pinning
            && self.onset.is_some()
            && self.steps.last().is_some_and(|s| {
                s.wrinkle_m.is_some() && s.wrinkle_amplitude > PIN_AMPLITUDE * thickness
            }))
        .then(|| PhasePin::at(&self.model, &xt))
        .flatten();
        let mut st = self
            .newton
            .solve_pinned(&self.model, &mut xt, &follow, pin.as_ref());
        s.solves += 1;
        if let (false, Some(p)) = (st.status.is_success(), predictor) {
            // the pure Newton steps diverged (far from any equilibrium): descend instead
            xt = p;
            st = self.newton.solve(&self.model, &mut xt, &self.opts);
            s.solves += 1;
        }
        if s.cut.keep(&st, d_try, &xt) {
            // not an equilibrium: neither recorded nor analysed, the descent goes on
            report_solve(observer, k, d_try, CONTINUED, st, None);
            let extrapolation = cfg
                .solver
                .extrapolate_cuts
                .then(|| s.cut.extrapolate(&self.model))
                .flatten();
            observer(Progress::Cut {
                step: k,
                depth: d_try,
                cut: s.cut.kept(),
                model: &self.model,
                x: &xt,
                extrapolation,
            });
            return Ok(false);
        }
        st = s.cut.finish(st);
        // (a cut solve not continued: why, [`super::descent_continuation`])
        let kind = s
            .cut
            .refusal()
            .unwrap_or(if resumed { CONTINUATION } else { "step" });
        let mut switched = false;
        let mut stability: Option<Stability> = None;
        let mut accepted = st.at_stable_equilibrium();
        let near_equilibrium = matches!(
            st.status,
            NewtonStatus::Converged | NewtonStatus::Stagnated | NewtonStatus::MaxIterations
        );
        if accepted || !sc.track || !near_equilibrium {
            report_solve(observer, k, d_try, kind, st, None);
        }
        let settled = matches!(st.status, NewtonStatus::Converged | NewtonStatus::Stagnated);
        if !accepted
            && sc.track
            && !sc.predict_onset
            && self.onset.is_none()
            && settled
            && !st.stable
            && (d_try - s.d_done) > sc.onset_resolution * d_try
            && s.bisections < 40
        {
            // the certificate says that the branch is unstable here: bisect on it alone
            // (λ₁ and the critical mode serve only at the narrowed bracket: the
            // interpolated onset and the switch)
            report_solve(observer, k, d_try, kind, st, None);
            self.bracket.unstable_by_certificate(d_try, xt);
            s.bisections += 1;
            return Ok(false);
        }
        if !accepted && sc.track && near_equilibrium {
            // is this (beside) an unstable equilibrium? its lowest mode says where to go
            if let Some((stab, mode)) =
                self.analyse_unstable(s, d_try, &xt, st, kind, settled, observer)
            {
                let lowest = stab.lowest();
                let on_branch = self.onset.is_none();
                let narrow = (d_try - s.d_done) <= sc.onset_resolution * d_try;
                let wide = lowest < 0.0 && on_branch && !narrow && s.bisections < 40;
                if wide && settled {
                    // narrow the bracket of the onset before switching
                    s.bisections += 1;
                    return Ok(false);
                }
                // (a solve cut by max_iter and not continued beside an unstable state of the
                // branch moves no end of the bracket: the increment is halved, where the same
                // depth retried would give the same solve again)
                if lowest < 0.0 && sc.switch_branch && !wide {
                    let last_chance = on_branch && narrow;
                    let switch = self.switch_branch(
                        s,
                        d_try,
                        &xt,
                        &mode.vectors[0],
                        lowest,
                        last_chance,
                        observer,
                    )?;
                    if let Some((xs, st2)) = switch {
                        xt = xs;
                        st = st2;
                        accepted = true;
                        switched = true;
                    }
                }
                if !accepted {
                    stability = Some(stab);
                }
            }
        }
        if accepted {
            let trial = super::recording::Trial {
                d_try,
                xt,
                st,
                switched,
                stability,
                in_bracket: bracket.is_some() || jump_top.is_some(),
            };
            return Ok(self.record(s, trial, observer));
        }
        s.halvings += 1;
        s.inc *= 0.5;
        self.stepping.failed();
        if s.halvings > cfg.solver.max_halvings {
            return Err(RunError::Solver {
                step: k,
                depth: s.d_done,
                stats: Box::new(st),
                lowest_eigenvalue: stability.map(|s| s.lowest()),
            });
        }
        Ok(false)
    }

    /// The predictor at `d_try` from the last accepted state at `d_done` (`xt` = that state):
    /// the tangent where held (always with `solver.predictor = "tangent"`, else for the
    /// first step only), else the secant through the last two accepted states.
    fn predict(&self, xt: &mut [f64], d_try: f64, d_done: f64) {
        let use_tangent = self.cfg.solver.predictor == Predictor::Tangent;
        let tangent_now = self
            .tangent
            .as_ref()
            .filter(|_| use_tangent || self.x_prev.is_none());
        if let Some(tg) = tangent_now {
            for d in 0..xt.len() {
                if !self.model.fixed[d] {
                    xt[d] += (d_try - d_done) * tg[d];
                }
            }
        } else if let Some(xp) = &self.x_prev {
            // secant predictor from the last two converged states
            let prev_d = self.steps.len().checked_sub(2).map(|i| self.steps[i].depth);
            if let Some(pd) = prev_d {
                let span = d_done - pd;
                if span > 0.0 {
                    let a = (d_try - d_done) / span;
                    for d in 0..xt.len() {
                        if !self.model.fixed[d] {
                            xt[d] += a * (self.x[d] - xp[d]);
                        }
                    }
                }
            }
        }
    }

    /// The depth `d_try` imposed: the pole moved (point indenter) or the tip placed. With a
    /// tip the predictor (not a cut solve's iterate, `resumed`) also has its pole at the
    /// tip's lowest point and its nodes inside the tip pushed onto it.
    fn impose_depth(&mut self, xt: &mut [f64], d_try: f64, resumed: bool) {
        if self.point || !resumed {
            xt[self.pole_z] = self.z0 - d_try;
        }
        if !self.point {
            self.model.tip = super::sectors::tip_at(self.cfg, self.z0, d_try);
            if let (Some(tip), false) = (&self.model.tip, resumed) {
                tip.push_out(xt, self.model.n_nodes(), &self.model.fixed);
            }
        }
    }
}
