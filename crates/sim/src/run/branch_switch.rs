//! The branch switch at an unstable equilibrium: the run leaves it along its critical mode
//! (the lowest eigenvector of the Hessian, [`crate::stability`]) and solves from there for a
//! stable state.
//!
//! On the axisymmetric branch (at the narrowed onset bracket's unstable end) the start is the
//! state plus the mode scaled to `stability.switch_amplitude` thicknesses of normal
//! deflection, tried with both signs, then three times as far ([`SWITCH_FACTORS`]): the
//! bifurcation is symmetric in the amplitude, and from a supercritical one's near neighbour a
//! small kick lands on the wrinkled branch. At a secondary instability (after the onset) the
//! start goes along the mode as far as the energy falls ([`lowest_along_mode`]). The solves
//! use the run's tight tolerance: the switch lands near the bifurcation, where the branch is
//! soft.

use super::loading_path::{report_solve, LoadPath, LoadStep};
use super::mode_descent::lowest_along_mode;
use super::{Progress, RunError};
use crate::solver::NewtonStats;
use crate::stability::scaled_mode;

/// Multiples of `switch_amplitude` tried along the critical mode at an unstable state.
pub(super) const SWITCH_FACTORS: [f64; 4] = [1.0, -1.0, 3.0, -3.0];

impl LoadPath<'_> {
    /// From the unstable state `xt` at `d_try` (λ₁ = `lowest`, critical mode `mode`) onto a
    /// stable state: the first start of [`SWITCH_FACTORS`] whose solve ends at a stable
    /// equilibrium, with its statistics; None if none did. `last_chance`: the same depth would
    /// be retried with the same outcome (the narrowed bracket's end on the branch), so none
    /// is an error ([`RunError::BranchSwitch`]).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn switch_branch(
        &mut self,
        s: &mut LoadStep,
        d_try: f64,
        xt: &[f64],
        mode: &[f64],
        lowest: f64,
        last_chance: bool,
        observer: &mut dyn FnMut(Progress<'_>),
    ) -> Result<Option<(Vec<f64>, NewtonStats)>, RunError> {
        let on_branch = self.onset.is_none();
        let switch_amplitude = self.cfg.stability.switch_amplitude * self.cfg.shell.thickness;
        let mut last_switch = None;
        for factor in SWITCH_FACTORS {
            let v = scaled_mode(&self.model, mode, factor * switch_amplitude);
            let mut xs = if on_branch {
                let mut xs = xt.to_vec();
                for d in 0..xs.len() {
                    if !self.model.fixed[d] {
                        xs[d] += v[d];
                    }
                }
                xs
            } else {
                // a secondary instability: as far as the energy falls
                lowest_along_mode(&self.model, xt, &v).0
            };
            let st2 = self.newton.solve(&self.model, &mut xs, &self.opts);
            s.solves += 1;
            report_solve(observer, s.k, d_try, "switch", st2, None);
            last_switch = Some(st2);
            if st2.at_stable_equilibrium() {
                return Ok(Some((xs, st2)));
            }
        }
        match last_switch {
            Some(st2) if last_chance => Err(RunError::BranchSwitch {
                step: s.k,
                depth: d_try,
                lowest_eigenvalue: lowest,
                tries: SWITCH_FACTORS.len(),
                stats: Box::new(st2),
            }),
            _ => Ok(None),
        }
    }
}
