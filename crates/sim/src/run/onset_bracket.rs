//! The onset bracket of the loading path: the interval between the last stable state of the
//! axisymmetric branch and the first unstable one (the lowest eigenvalue of the Hessian
//! crosses zero in it, [`crate::stability`]), bisected to `stability.onset_resolution` of the
//! depth before the run switches along the critical mode ([`super::branch_switch`]), and its
//! two ends completed with their λ₁ so that the onset Δ_c can be interpolated
//! ([`super::onset::locate_onset`]).
//!
//! How an end is seen to be unstable: by the eigenpairs of a solve that settled beside an
//! unstable equilibrium; or, without `stability.predict_onset`, by the solve's Cholesky
//! certificate alone (no eigen-solve: λ₁ is left NaN and the state kept until the bracket is
//! narrow). A solve may also jump off the branch onto a stable wrinkled state before any
//! unstable state of the branch was seen: the interval below that jump is bisected the same
//! way, and the jump's state accepted once it is narrow.

use super::loading_path::{report_solve, LoadPath, LoadStep};
use super::onset::{complete_beyond, locate_onset, mode_eigenvalue, stability_at};
use super::{Progress, StepResult};
use crate::modes::{EigenOptions, Eigenpairs};
use crate::solver::NewtonStats;
use crate::stability::{analyse_with, Stability};

/// The first shift of an unstable state's eigen-solve, in units of λ₁ (< 0) of the last
/// unstable state analysed: the onset bracket's bisection moves toward the onset, where λ₁
/// is less negative, so the shifted Hessian factorizes at once (measured on the 66.5k-node
/// τ = 52.5 mesh: λ₁ = −8.1e7, −3.4e7, −1.3e7 Pa/m at Δ = 4.0, 3.875, 3.81).
const SHIFT_BELOW_UNSTABLE: f64 = 1.5;

/// The first stable state off the branch reached before the onset was bracketed by an
/// unstable state of the branch (the solver jumped onto the wrinkled branch).
pub(super) struct Jump {
    /// its depth
    pub(super) depth: f64,
    /// its state
    pub(super) state: Vec<f64>,
    /// its record
    pub(super) record: Box<StepResult>,
}

/// The onset bracket's upper ends while it is narrowed.
#[derive(Default)]
pub(super) struct OnsetBracket {
    /// an unstable state of the axisymmetric branch seen beyond the last stable one: (δ, λ₁)
    pub(super) beyond: Option<(f64, f64)>,
    /// its state, while its λ₁ is not computed (bisected on the certificate alone)
    pub(super) beyond_state: Option<Vec<f64>>,
    /// a jump off the branch; the interval below it is bisected as the bracket above is
    pub(super) jumped: Option<Jump>,
    /// the first shift of the next unstable state's eigen-solve (`EigenOptions::first_shift`)
    pub(super) shift_hint: Option<f64>,
    /// the lowest eigenvector at the unstable end `beyond` (the critical mode), where computed
    pub(super) critical_mode: Option<Vec<f64>>,
    /// the critical mode's eigenvalue at the stable end (its depth and value), once the
    /// bracket's ends are completed ([`LoadPath::complete_bracket_ends`])
    pub(super) stable_critical: Option<(f64, f64)>,
}

impl OnsetBracket {
    /// The bracket's unstable end above `d_done` and the depth of a jump, while the onset is
    /// not located (the unstable end only with `stability.track`).
    pub(super) fn tops(
        &self,
        track: bool,
        onset_located: bool,
        d_done: f64,
    ) -> (Option<(f64, f64)>, Option<f64>) {
        let bracket = self
            .beyond
            .filter(|b| track && !onset_located && b.0 > d_done);
        let jump_top = self
            .jumped
            .as_ref()
            .map(|j| j.depth)
            .filter(|_| !onset_located);
        (bracket, jump_top)
    }

    /// A state at `depth` that the certificate says is unstable: the bracket's new upper
    /// end, its λ₁ not computed (NaN) and its state kept for when the bracket is narrow.
    pub(super) fn unstable_by_certificate(&mut self, depth: f64, state: Vec<f64>) {
        self.beyond = Some((depth, f64::NAN));
        self.beyond_state = Some(state);
        self.critical_mode = None;
    }
}

impl LoadPath<'_> {
    /// The two ends of a narrowed bracket completed before the onset is located: λ₁ of the
    /// lower end (the last accepted state, `x`) if the record has none (without
    /// `predict_onset` stable states are not analysed), then λ₁ of the upper end if it was
    /// bisected on the certificate alone, with the first shift hinted by the last unstable
    /// state ([`complete_beyond`]); then the eigenvalue of the unstable end's critical mode at
    /// the lower end, for the interpolation of the onset ([`crate::stability`], "Onset").
    pub(super) fn complete_bracket_ends(&mut self) {
        if let Some(last) = self
            .steps
            .last_mut()
            .filter(|s| s.step > 0 && s.stability.is_none())
        {
            last.stability = stability_at(
                &self.model,
                &mut self.newton,
                &self.x,
                &self.metric,
                &self.eig,
            );
        }
        let unstable = EigenOptions {
            first_shift: self.bracket.shift_hint,
            ..self.eig
        };
        complete_beyond(
            &self.model,
            &mut self.newton,
            &self.metric,
            &unstable,
            &mut self.bracket.beyond,
            &mut self.bracket.beyond_state,
            &mut self.bracket.critical_mode,
        );
        let lower = self
            .steps
            .last()
            .filter(|s| s.step > 0 && s.stability.as_ref().is_some_and(|st| st.lowest() > 0.0))
            .map(|s| s.depth);
        if let (Some(d), Some(v)) = (lower, self.bracket.critical_mode.as_ref()) {
            let l = mode_eigenvalue(&self.model, &self.x, &self.metric, v);
            self.bracket.stable_critical = Some((d, l));
        }
    }

    /// λ₁ of the bracket's lower end (the last accepted state, `x`, the inflated one
    /// included) where its record has none: skipped far from the predicted onset.
    pub(super) fn analyse_lower_end(&mut self) {
        if let Some(last) = self.steps.last_mut().filter(|s| s.stability.is_none()) {
            last.stability = stability_at(
                &self.model,
                &mut self.newton,
                &self.x,
                &self.metric,
                &self.eig,
            );
        }
    }

    /// The jump's state accepted once the interval below it is narrow: the bracket's ends
    /// completed, the onset located below the jump and the jump recorded in load step `s`;
    /// true if that ends the step.
    pub(super) fn accept_jump(
        &mut self,
        s: &mut LoadStep,
        jump: Jump,
        observer: &mut dyn FnMut(Progress<'_>),
    ) -> bool {
        let Jump {
            depth,
            state,
            mut record,
        } = jump;
        self.complete_bracket_ends();
        // no tangent of that state held: the secant from here
        self.tangent = None;
        self.x_prev = Some(std::mem::replace(&mut self.x, state));
        s.d_done = depth;
        record.step = s.k;
        let o = locate_onset(
            &self.steps,
            self.bracket.beyond,
            self.bracket.stable_critical,
            &record,
        );
        self.steps.push(*record);
        self.onset = Some(o);
        if s.d_done < s.d_goal - 1e-15 * s.d_goal.abs().max(1e-300) {
            return false;
        }
        self.report_recorded(observer);
        true
    }

    /// The eigenpairs of a solve at `d_try` (state `xt`, statistics `st`) that ended beside
    /// an equilibrium the certificate does not call stable, reported with its λ₁ (`kind`);
    /// on the branch an unstable state that `settled` (converged or stagnated) becomes the
    /// bracket's upper end and the lower end gets its λ₁. None where the eigen-solve failed.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn analyse_unstable(
        &mut self,
        s: &LoadStep,
        d_try: f64,
        xt: &[f64],
        st: NewtonStats,
        kind: &'static str,
        settled: bool,
        observer: &mut dyn FnMut(Progress<'_>),
    ) -> Option<(Stability, Eigenpairs)> {
        let mut g = vec![0.0; xt.len()];
        let mut h = vec![0.0; self.model.pattern.nnz()];
        self.model.assemble(xt, &mut g, &mut h);
        let on_branch = self.onset.is_none();
        let unstable = EigenOptions {
            // on the branch only (a secondary instability's λ₁ is unrelated)
            first_shift: self.bracket.shift_hint.filter(|_| on_branch),
            ..self.eig
        };
        let analysis = analyse_with(
            &self.model,
            &mut self.newton.fact,
            &h,
            &self.metric,
            &unstable,
        );
        let Ok((stab, ep)) = analysis else {
            report_solve(observer, s.k, d_try, "step (eigen-solve failed)", st, None);
            return None;
        };
        let lowest = stab.lowest();
        if lowest < 0.0 {
            self.bracket.shift_hint = Some(SHIFT_BELOW_UNSTABLE * lowest);
        }
        report_solve(observer, s.k, d_try, kind, st, Some(lowest));
        // a stagnated solve beside an unstable equilibrium is evidence of the instability at
        // d_try too (`settled`): without it the bisection would retry the same depth (seen
        // on a jittered ring mesh: 40 identical stagnated solves)
        if lowest < 0.0 && on_branch && settled {
            self.bracket.beyond = Some((d_try, lowest));
            self.bracket.beyond_state = None;
            self.bracket.critical_mode = ep.vectors.first().cloned();
            self.analyse_lower_end();
        }
        Some((stab, ep))
    }
}
