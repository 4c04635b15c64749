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
//!
//! Extrapolation (`solver.extrapolate_cuts`). A descent that crawls (issue 10: the 66.5k-node
//! τ = 52.5 step Δ 13 → 13.5, where an m = 5 subharmonic of the m = 10 pattern grows at a
//! steady 1e-2 mm per iteration) moves along a valley that the Newton steps follow in short
//! strides. From the second cut on, the next start is pushed along the net motion of the
//! last cut solve, d = x_k − x_{k−1} (both at the same depth): x_k + α d with α doubled from
//! 1 while the energy falls (at most [`MAX_DOUBLINGS`] doublings), the lowest kept. It only
//! ever lowers the energy of the start, so the continued solve is the same descent from a
//! lower point; nothing of it is recorded either.

use crate::solver::{EnergyProblem, NewtonStats, NewtonStatus};

/// The continuation of cut descents within one load step (see the module documentation).
#[derive(Debug)]
pub(super) struct DescentContinuation {
    /// continuations still allowed in this load step
    left: usize,
    /// the depth and last iterate of a cut solve, the next attempt's start
    start: Option<(f64, Vec<f64>)>,
    /// the cut solves of the chain so far, their counts summed
    spent: Option<NewtonStats>,
    /// solves kept in this load step
    kept: usize,
    /// the cut iterate of the chain before the last one (whose net motion is extrapolated)
    previous: Option<Vec<f64>>,
    /// the chain's last cut iterate and its depth
    last_cut: Option<(f64, Vec<f64>)>,
}

/// Doublings of the extrapolation factor α (1, 2, 4, …, 2^MAX_DOUBLINGS).
pub(super) const MAX_DOUBLINGS: usize = 5;

/// What an extrapolation of a cut descent did ([`DescentContinuation::extrapolate`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extrapolation {
    /// the factor α of the last cut solve's net motion added to its last iterate
    pub factor: f64,
    /// the energy of the extrapolated start minus that of the cut iterate \[J\] (< 0)
    pub energy_change: f64,
    /// max |α d| over the DOFs \[m, or rad for edge angles\]
    pub max_move: f64,
}

impl DescentContinuation {
    /// A load step's budget: `max_continuations` (`solver.max_continuations`).
    pub(super) fn new(max_continuations: usize) -> Self {
        DescentContinuation {
            left: max_continuations,
            start: None,
            spent: None,
            kept: 0,
            previous: None,
            last_cut: None,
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
        self.kept += 1;
        // the cut iterate before this one, if this solve continued it (same chain)
        self.previous = self.last_cut.take().map(|c| c.1);
        self.last_cut = Some((depth, x.to_vec()));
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
        self.previous = None;
        self.last_cut = None;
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

    /// Pushes the kept start along the last cut solve's net motion while the energy falls
    /// (module documentation); `None` where there is no earlier cut iterate in the chain or
    /// the first trial (α = 1) does not lower the energy: the start is then the cut iterate.
    pub(super) fn extrapolate<M: EnergyProblem + ?Sized>(
        &mut self,
        model: &M,
    ) -> Option<Extrapolation> {
        self.extrapolate_with(model.fixed(), |x| model.energy(x).0)
    }

    /// [`DescentContinuation::extrapolate`] with the fixed-DOF mask and the energy given.
    fn extrapolate_with(
        &mut self,
        fixed: &[bool],
        energy: impl Fn(&[f64]) -> f64,
    ) -> Option<Extrapolation> {
        let prev = self.previous.as_ref()?;
        let (_, x) = self.start.as_mut()?;
        let d: Vec<f64> = x
            .iter()
            .zip(prev)
            .enumerate()
            .map(|(i, (a, b))| if fixed[i] { 0.0 } else { a - b })
            .collect();
        let e0 = energy(x);
        let mut best = (0.0, e0);
        let mut trial = vec![0.0; x.len()];
        let mut alpha = 1.0;
        for _ in 0..=MAX_DOUBLINGS {
            for i in 0..x.len() {
                trial[i] = x[i] + alpha * d[i];
            }
            let e = energy(&trial);
            if !(e.is_finite() && e < best.1) {
                break;
            }
            best = (alpha, e);
            alpha *= 2.0;
        }
        if best.0 == 0.0 {
            return None;
        }
        let max_move = d.iter().fold(0.0f64, |m, v| m.max(v.abs())) * best.0;
        for i in 0..x.len() {
            x[i] += best.0 * d[i];
        }
        // the next extrapolation follows the next solve's own motion, from this start
        if let Some(lc) = self.last_cut.as_mut() {
            lc.1.copy_from_slice(x);
        }
        Some(Extrapolation {
            factor: best.0,
            energy_change: best.1 - e0,
            max_move,
        })
    }

    /// How many solves of this load step were kept (cut and continued).
    pub(super) fn kept(&self) -> usize {
        self.kept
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

    /// Along E = (x₀ − 10)² + x₁² with x₁ fixed at 3: cut iterates x₀ = 0 then 1, so d = 1;
    /// the trials x₀ = 2, 3, 5, 9, 17 (α = 1, 2, 4, 8, 16) have E − 9 = 64, 49, 25, 1, 49: α = 8
    /// is kept (x₀ = 9, ΔE = 1 − 81), the fixed DOF stays, and the next extrapolation follows
    /// the next solve's motion from that start.
    #[test]
    fn extrapolation_goes_down_the_descent_while_the_energy_falls() {
        let energy = |x: &[f64]| (x[0] - 10.0).powi(2) + x[1] * x[1];
        let fixed = [false, true];
        let cut = stats(NewtonStatus::MaxIterations);
        let mut c = DescentContinuation::new(10);
        assert!(c.keep(&cut, 0.1, &[0.0, 3.0]));
        assert!(
            c.extrapolate_with(&fixed, energy).is_none(),
            "no earlier cut iterate"
        );
        assert!(c.keep(&cut, 0.1, &[1.0, 3.0]));
        let e = c.extrapolate_with(&fixed, energy).expect("extrapolated");
        assert_eq!((e.factor, e.energy_change, e.max_move), (8.0, -80.0, 8.0));
        assert_eq!(c.take(), Some((0.1, vec![9.0, 3.0])));
        // the next solve moves from 9 to 9.5: α = 1 gives 10 (E − 9 = 0), α = 2 gives 10.5
        assert!(c.keep(&cut, 0.1, &[9.5, 3.0]));
        let e = c.extrapolate_with(&fixed, energy).expect("extrapolated");
        assert_eq!((e.factor, e.energy_change), (1.0, -0.25));
        // past the minimum no trial lowers the energy: the start stays the cut iterate
        assert!(c.keep(&cut, 0.1, &[10.5, 3.0]));
        assert!(c.extrapolate_with(&fixed, energy).is_none());
        assert_eq!(c.take(), Some((0.1, vec![10.5, 3.0])));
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
