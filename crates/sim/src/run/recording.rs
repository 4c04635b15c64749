//! The recording of an accepted state of the loading path: its tangent (while the solve's
//! factor is that of its Hessian), its eigenpairs where they serve, its record
//! ([`StepResult`]: F, energies, the wrinkle measures), the onset where this state is the
//! first off the branch, and the checkpoint at the end of a load step.
//!
//! A state that left the axisymmetric branch before the onset was bracketed (a jump, see
//! [`super::onset_bracket`]) is kept aside, not recorded, while the interval below it is
//! wider than `stability.onset_resolution`.

use super::loading_path::{LoadPath, LoadStep, PIN_AMPLITUDE};
use super::onset::locate_onset;
use super::onset_bracket::Jump;
use super::predictor::{tangent_with_held_factor, without_rotation};
use super::setup::{indenter_force, step_result};
use super::Progress;
use crate::config::Predictor;
use crate::modes::EigenOptions;
use crate::solver::NewtonStats;
use crate::stability::{analyse_with, eigen_worthwhile, Stability};

/// An accepted solve of an attempt.
pub(super) struct Trial {
    /// its depth
    pub(super) d_try: f64,
    /// its state
    pub(super) xt: Vec<f64>,
    /// its statistics (of the switch's solve where it switched)
    pub(super) st: NewtonStats,
    /// reached by the branch switch
    pub(super) switched: bool,
    /// its eigenpairs' summary, where computed
    pub(super) stability: Option<Stability>,
    /// the attempt bisected the onset bracket or the interval below a jump
    pub(super) in_bracket: bool,
}

impl LoadPath<'_> {
    /// Records the accepted `trial` of load step `s` (module documentation); true if that
    /// ends the step, false after a sub-step or where a jump is kept aside.
    pub(super) fn record(
        &mut self,
        s: &mut LoadStep,
        trial: Trial,
        observer: &mut dyn FnMut(Progress<'_>),
    ) -> bool {
        let Trial {
            d_try,
            xt,
            st,
            switched,
            mut stability,
            in_bracket,
        } = trial;
        let cfg = self.cfg;
        let sc = &cfg.stability;
        let thickness = cfg.shell.thickness;
        let use_tangent = cfg.solver.predictor == Predictor::Tangent;
        // the tangent at the accepted state while the solve's factor is that of its
        // Hessian (the eigen-solves below factorize shifted matrices)
        let tangent_here = (self.point && use_tangent && st.stable).then(|| {
            tangent_with_held_factor(
                &self.model,
                &mut self.newton,
                &xt,
                self.pole_z,
                1e-3 * cfg.mesh.h_min,
            )
        });
        // the eigenpairs where they serve: near the predicted onset and in its
        // bracket (or at every step if asked); elsewhere the solve's Cholesky
        // certificate says that the state is stable
        let analysed: Vec<(f64, f64)> = self
            .steps
            .iter()
            .filter(|s| s.step > 0)
            .filter_map(|s| s.stability.as_ref().map(|st| (s.depth, st.lowest())))
            .filter(|(_, l)| *l > 0.0)
            .collect();
        // (without `predict_onset`: none at stable states of the branch; the
        // bracket's lower end is analysed once the bracket is narrow)
        let eigen = sc.every_step
            || (self.onset.is_none()
                && !switched
                && sc.predict_onset
                && (in_bracket || eigen_worthwhile(&analysed, d_try, s.step_len)));
        if sc.track && eigen {
            // the solve ended at a stable state: its last factor is that of H
            let h = self.newton.hessian().to_vec();
            let held = EigenOptions {
                factored_at_zero: true,
                ..self.eig
            };
            if let Ok((stab, _)) =
                analyse_with(&self.model, &mut self.newton.fact, &h, &self.metric, &held)
            {
                stability = Some(stab);
            }
        }
        let mut r = step_result(
            &self.model,
            &xt,
            indenter_force(&self.model, &xt, self.newton.gradient(), self.pole),
            s.k,
            d_try,
            st,
            s.solves,
            &self.reference,
        );
        r.stability = stability;
        r.switched = switched;
        let left = self
            .steps
            .last()
            .is_some_and(|p| r.left_branch(p, thickness));
        let narrow = (d_try - s.d_done) <= sc.onset_resolution * d_try;
        if left && !switched && sc.track && self.onset.is_none() && !narrow && s.bisections < 40 {
            // jumped off the branch: narrow the interval below before accepting
            self.analyse_lower_end();
            if self.bracket.jumped.as_ref().is_none_or(|j| d_try < j.depth) {
                self.bracket.jumped = Some(Jump {
                    depth: d_try,
                    state: xt,
                    record: Box::new(r),
                });
            }
            s.bisections += 1;
            return false;
        }
        self.tangent = tangent_here.map(|mut t| {
            if cfg.solver.phase_pinning
                && r.wrinkle_m.is_some()
                && r.wrinkle_amplitude > PIN_AMPLITUDE * thickness
            {
                without_rotation(&self.model, &xt, &mut t);
            }
            t
        });
        if self.onset.is_none() && left {
            // the onset is located below: the bracket's ends need their λ₁
            self.complete_bracket_ends();
        }
        self.x_prev = Some(std::mem::replace(&mut self.x, xt));
        let used = d_try - s.d_done;
        // a sub-step of the rounding residue left below a step's target says nothing
        // about the Newton count (a run fell into 2e-18 m increments after one)
        let least = s.step_len / f64::powi(2.0, cfg.solver.max_halvings as i32);
        if used > 1e-6 * s.step_len && !in_bracket {
            self.inc_hint = self
                .stepping
                .next_increment(&r.stats, used, s.step_len)
                .max(least);
            s.inc = self.inc_hint;
        }
        s.d_done = d_try;
        let onset = if self.onset.is_none() && left {
            Some(locate_onset(
                &self.steps,
                self.bracket.beyond,
                self.bracket.stable_critical,
                &r,
            ))
        } else {
            None
        };
        self.steps.push(r);
        if let Some(o) = onset {
            self.onset = Some(o);
        }
        if s.d_done < s.d_goal - 1e-15 * s.d_goal.abs().max(1e-300) {
            // intermediate sub-step: record it so the predictor stays consistent
            return false;
        }
        self.report_recorded(observer);
        true
    }
}
