//! A load step's solve that hits `solver.max_iter` keeps its descent: the step's next attempt
//! starts from the failed solve's last iterate, at the same depth, instead of halving the
//! increment from the last accepted state (which threw the iterations away: on the 66.5k-node
//! τ = 52.5 run the step Δ 13 → 13.5 descended for 106 iterations at about −1e-3 J each
//! before it was cut).
//!
//! Which iterate. A descent solve (`follow_saddle` off) accepts a step only where the energy
//! does not rise above the Armijo bound plus the round-off slack of the energy sum
//! ([`crate::solver`], 1e-12 of its magnitude), so its last iterate is its lowest-energy
//! iterate to that slack. A saddle-following solve (pure Newton steps) is not monotone, and
//! the run replaces a failed one by a descent solve from the same predictor before this
//! policy sees it; the continued attempts are descents.
//!
//! What is recorded. Nothing: a continued iterate is a start, never an equilibrium. A state
//! is recorded only when a later attempt converges (with the run's usual acceptance:
//! converged or stagnated at a stable state); an attempt that fails otherwise, or the last
//! allowed continuation's failure, falls back to the halving from the last accepted state.
//! The bound `solver.max_continuations` counts per load step (a halved sub-step shares it),
//! so a step costs at most `(max_continuations + 1) · max_iter` iterations before the
//! halving. The statistics of the solve that ends a chain of continued attempts are the
//! chain's ([`DescentContinuation::finish`]): iterations, shifts, factorizations, CG
//! iterations and the energy change summed, the status, residual and certificate its own;
//! so the load stepping sees what the step cost.

use crate::solver::{NewtonStats, NewtonStatus};

/// The continuation of cut descents within one load step (see the module documentation).
#[derive(Debug)]
pub(super) struct DescentContinuation {
    /// continuations still allowed in this load step
    left: usize,
    /// the depth and last iterate of a cut solve, the next attempt's start
    start: Option<(f64, Vec<f64>)>,
    /// the cut solves of the chain so far, their counts summed
    spent: Option<NewtonStats>,
}

impl DescentContinuation {
    /// A load step's budget: `max_continuations` (`solver.max_continuations`).
    pub(super) fn new(max_continuations: usize) -> Self {
        DescentContinuation {
            left: max_continuations,
            start: None,
            spent: None,
        }
    }

    /// Keeps the solve's last iterate `x` at `depth` as the next attempt's start if the
    /// solve hit the iteration limit and a continuation is left; true if kept.
    pub(super) fn keep(&mut self, stats: &NewtonStats, depth: f64, x: &[f64]) -> bool {
        self.start = None;
        if stats.status != NewtonStatus::MaxIterations || self.left == 0 || !x_finite(x) {
            return false;
        }
        self.left -= 1;
        self.start = Some((depth, x.to_vec()));
        self.spent = Some(match self.spent.take() {
            Some(s) => sum(s, stats),
            None => *stats,
        });
        true
    }

    /// The statistics of a solve that was not kept, with the counts of the cut solves that
    /// led to it added (module documentation); the chain ends here.
    pub(super) fn finish(&mut self, stats: NewtonStats) -> NewtonStats {
        match self.spent.take() {
            Some(s) => NewtonStats {
                status: stats.status,
                residual: stats.residual,
                stable: stats.stable,
                pin_force: stats.pin_force,
                stable_only_pinned: stats.stable_only_pinned,
                ..sum(s, &stats)
            },
            None => stats,
        }
    }

    /// The kept start (depth, state) for the next attempt, if any (taken once).
    pub(super) fn take(&mut self) -> Option<(f64, Vec<f64>)> {
        self.start.take()
    }
}

/// `a` with the counts of `b` added (status, residual and certificate those of `a`).
fn sum(a: NewtonStats, b: &NewtonStats) -> NewtonStats {
    let mut causes = a.causes;
    causes.absorb(&b.causes);
    NewtonStats {
        iterations: a.iterations + b.iterations,
        shifts: a.shifts + b.shifts,
        factorizations: a.factorizations + b.factorizations,
        cg_iterations: a.cg_iterations + b.cg_iterations,
        causes,
        energy_change: a.energy_change + b.energy_change,
        ..a
    }
}

fn x_finite(x: &[f64]) -> bool {
    x.iter().all(|v| v.is_finite())
}

/// The `kind` of a solve that the next attempt continues ([`super::Progress::Solve`]).
pub(super) const CONTINUED: &str =
    "step (max_iter reached: the next solve continues from its last iterate, same depth)";
/// The `kind` of a solve that started from a cut solve's last iterate.
pub(super) const CONTINUATION: &str = "continued step";

#[cfg(test)]
mod tests {
    use super::*;

    fn stats(status: NewtonStatus) -> NewtonStats {
        NewtonStats {
            status,
            iterations: 3,
            residual: 1e-3,
            shifts: 0,
            factorizations: 1,
            stable: true,
            cg_iterations: 0,
            causes: Default::default(),
            pin_force: 0.0,
            stable_only_pinned: false,
            energy_change: -1.0,
        }
    }

    #[test]
    fn keeps_only_cut_solves_and_only_as_often_as_allowed() {
        let mut c = DescentContinuation::new(2);
        let x = [1.0, 2.0];
        for s in [
            NewtonStatus::Converged,
            NewtonStatus::LineSearchFailed,
            NewtonStatus::Stagnated,
            NewtonStatus::NonFinite,
        ] {
            assert!(!c.keep(&stats(s), 0.1, &x));
            assert!(c.take().is_none());
        }
        assert!(!c.keep(&stats(NewtonStatus::MaxIterations), 0.1, &[f64::NAN]));
        assert!(c.keep(&stats(NewtonStatus::MaxIterations), 0.1, &x));
        assert_eq!(c.take(), Some((0.1, x.to_vec())));
        assert!(c.take().is_none());
        // the solve that ends the chain carries the chain's counts, its own status
        let mut last = stats(NewtonStatus::Converged);
        last.residual = 1e-10;
        let whole = c.finish(last);
        assert_eq!((whole.iterations, whole.factorizations), (6, 2));
        assert_eq!(
            (whole.status, whole.residual),
            (NewtonStatus::Converged, 1e-10)
        );
        assert_eq!(whole.energy_change, -2.0);
        assert_eq!(c.finish(last), last, "the chain ended");
        assert!(c.keep(&stats(NewtonStatus::MaxIterations), 0.2, &x));
        // the budget spent: refused, and no stale start left for the attempt after the halving
        assert!(!c.keep(&stats(NewtonStatus::MaxIterations), 0.2, &x));
        assert!(c.take().is_none());
    }
}
