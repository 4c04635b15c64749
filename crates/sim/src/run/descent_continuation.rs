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
//! Which cut solves ([`worth_continuing`]). Only those whose descent is going somewhere: the
//! energy fell during the cut solve, and its residual (relative to the force scale, as
//! `rtol`) either ends at most [`NEAR_EQUILIBRIUM`] = 1e-2 or fell a hundredfold during the
//! solve ([`FELL_BY`]). Chosen from the measured traces of session 8
//! (`SHELLINDENT_NEWTON_TRACE`; the runs' rtol 1e-6):
//!
//! * continued and converged: the 66.5k-node τ = 52.5 step Δ 13 → 13.5 (21 cuts of 13
//!   iterations, 279 in all): the energy fell in every cut (−64 J in the first, −8.3e-5 J in
//!   the 21st); the residual rose during 8 of them (up to 19.6× its start, 4.6e-6 → 9.0e-5)
//!   and ended at 4.6e-6 … 1.8e-4 (4.6 … 182 rtol). The τ = 378 step 85 (cut at 200):
//!   1.5e-4 → 6.7e-6, −11.4 J. And the tests' one-iteration cuts (rtol 1e-9): the inflation's
//!   first iterate rises 3.2e-4 → 1.0e-3 (1e6 rtol) while the energy falls by 13 J, and
//!   converges when continued — so a bound in units of rtol would refuse what converges;
//! * hopeless: the τ = 26.2 7-fold sector step from Δ = 21.07 (the point load's near field):
//!   from 2.38 and 18.9 at the start, the residual never came below 0.29 and 3.8 (0.12 and
//!   0.20 of the start) at any iteration of its 70 and 35, and rose to 1e2 … 1e5 while the
//!   energy stalled (−5.5 J in the first 25 iterations, |ΔE| < 1e-5 J per iteration after):
//!   wherever `max_iter` had cut it, it is refused (session 8's rule continued it).
//!
//! Between the two: 55× above the largest end residual continued in session 8's runs, 29×
//! below the smallest of the hopeless ones. A refused cut falls back to the halving, and is
//! reported with the reason as the solve's kind ([`REFUSED_ENERGY`], [`REFUSED_RESIDUAL`],
//! [`REFUSED_BUDGET`]).
//!
//! Extrapolation (`solver.extrapolate_cuts`). A descent that crawls (issue 10: the 66.5k-node
//! τ = 52.5 step Δ 13 → 13.5, where an m = 5 subharmonic of the m = 10 pattern grows at a
//! steady 1e-2 mm per iteration) moves along a valley that the Newton steps follow in short
//! strides. From the second cut on, the next start is pushed along the net motion of the
//! last cut solve, d = x_k − x_{k−1} (both at the same depth): x_k + α d with α doubled from
//! 1 while the energy falls (at most [`MAX_DOUBLINGS`] doublings), the lowest kept. It only
//! ever lowers the energy of the start, so the continued solve is the same descent from a
//! lower point; nothing of it is recorded either. Measured on that step (session 8, cuts of
//! 13 iterations): the first trial already raised the energy at every cut (2–21), so the
//! start stayed the cut iterate: the descent's path curves within one cut's motion (the
//! m = 5 subharmonic grows, then m = 9 takes over from m = 10). Off by default. The plain
//! continuation did the step: 279 iterations in 21 cuts, converged at m = 9.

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
    /// why the last solve cut by max_iter was not kept (a [`super::Progress::Solve`] kind)
    refused: Option<&'static str>,
}

/// A cut solve whose residual fell to this fraction of its start during the solve is
/// continued (module documentation: the hopeless τ = 26.2 solves came to 0.12 at best).
pub(super) const FELL_BY: f64 = 1e-2;
/// A cut solve whose residual (relative to the force scale, as rtol) ends at most this is
/// continued whatever the residual did during the solve (module documentation: the cut
/// solves that converged ended at 1.8e-4 at most in session 8's runs and 1e-3 in the tests,
/// the hopeless ones never came below 0.29).
pub(super) const NEAR_EQUILIBRIUM: f64 = 1e-2;

/// Whether a solve cut by `max_iter` is worth continuing: the energy fell during it, and its
/// residual fell by [`FELL_BY`] or ends at most [`NEAR_EQUILIBRIUM`] (module documentation).
/// Otherwise the reason, as a [`super::Progress::Solve`] kind.
pub(super) fn worth_continuing(stats: &NewtonStats) -> Result<(), &'static str> {
    // (a NaN energy change is no fall)
    let fell = stats.energy_change < 0.0;
    if !fell {
        return Err(REFUSED_ENERGY);
    }
    if stats.residual <= FELL_BY * stats.start_residual || stats.residual <= NEAR_EQUILIBRIUM {
        Ok(())
    } else {
        Err(REFUSED_RESIDUAL)
    }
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
            refused: None,
        }
    }

    /// Keeps the solve's last iterate `x` at `depth` as the next attempt's start if the
    /// solve hit the iteration limit, a continuation is left and it is
    /// [`worth_continuing`]; true if kept. Where not: why, in [`DescentContinuation::refusal`].
    pub(super) fn keep(&mut self, stats: &NewtonStats, depth: f64, x: &[f64]) -> bool {
        self.start = None;
        self.refused = None;
        if stats.status != NewtonStatus::MaxIterations || !x_finite(x) {
            return false;
        }
        if self.left == 0 {
            self.refused = Some(REFUSED_BUDGET);
            return false;
        }
        if let Err(why) = worth_continuing(stats) {
            self.refused = Some(why);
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

    /// Why the last solve cut by max_iter was not continued, if it was not: the kind to
    /// report it with.
    pub(super) fn refusal(&self) -> Option<&'static str> {
        self.refused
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
/// The `kind` of a cut solve not continued: its energy did not fall.
pub(super) const REFUSED_ENERGY: &str =
    "step (max_iter reached, not continued: the energy did not fall during the solve)";
/// The `kind` of a cut solve not continued: its residual neither fell nor is small.
pub(super) const REFUSED_RESIDUAL: &str =
    "step (max_iter reached, not continued: the residual neither fell a hundredfold during the solve nor ends below 1e-2 of the force scale)";
/// The `kind` of a cut solve not continued: `solver.max_continuations` spent.
pub(super) const REFUSED_BUDGET: &str =
    "step (max_iter reached, not continued: solver.max_continuations spent in this load step)";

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
            start_residual: 1.0,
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
        assert_eq!(c.refusal(), Some(REFUSED_BUDGET));
        assert!(c.take().is_none());
    }

    /// A cut solve with the given start and end residual and energy change.
    fn cut(start_residual: f64, residual: f64, energy_change: f64) -> NewtonStats {
        NewtonStats {
            start_residual,
            residual,
            energy_change,
            ..stats(NewtonStatus::MaxIterations)
        }
    }

    /// The cut solves of session 8 that were continued and converged (module
    /// documentation, from their Newton traces) are still continued: the τ = 52.5 crawl's
    /// first cut (fell 4000-fold), its worst rise (19.6× its start, 90 rtol), its highest end
    /// (182 rtol), its last (6.9 rtol, −8.3e-5 J); τ = 378's cut at 200 iterations; the
    /// tests' first inflation iterate.
    #[test]
    fn the_cut_solves_that_converged_are_continued() {
        for st in [
            cut(1.919e-2, 4.562e-6, -64.36),
            cut(4.562e-6, 8.955e-5, -6.453e-4),
            cut(1.086e-4, 1.824e-4, -1.619e-2),
            cut(7.735e-6, 6.900e-6, -8.282e-5),
            cut(1.532e-4, 6.691e-6, -11.37),
            // the tests' inflation cut at one iteration (`run_api`, the CLI): rose 3.2×
            cut(3.245e-4, 1.040e-3, -12.97),
        ] {
            assert_eq!(worth_continuing(&st), Ok(()), "{st:?}");
            let mut c = DescentContinuation::new(4);
            assert!(c.keep(&st, 0.1, &[1.0]));
            assert_eq!(c.refusal(), None);
        }
        // far from equilibrium, but fallen a hundredfold: progress
        assert_eq!(worth_continuing(&cut(10.0, 0.05, -1.0)), Ok(()));
        assert_eq!(
            worth_continuing(&cut(10.0, 0.2, -1.0)),
            Err(REFUSED_RESIDUAL)
        );
    }

    /// The τ = 26.2 sector solves of session 8 (module documentation) are refused wherever
    /// max_iter had cut them: at their best iterate (0.29 from 2.38, 3.8 from 18.9: 0.12 and
    /// 0.20 of the start), at iteration 60 (377), at the end of the trace (1.4e5), though
    /// their energy fell; and a cut whose energy did not fall is refused with its own reason,
    /// even at a small residual.
    #[test]
    fn hopeless_cut_solves_are_refused_with_the_reason() {
        for st in [
            cut(2.378, 0.2914, -3.27),
            cut(18.88, 3.804, -2.095),
            cut(2.378, 377.5, -5.51),
            cut(18.88, 1.414e5, -2.10),
        ] {
            assert_eq!(worth_continuing(&st), Err(REFUSED_RESIDUAL), "{st:?}");
            let mut c = DescentContinuation::new(4);
            assert!(!c.keep(&st, 0.1, &[1.0]));
            assert_eq!(c.refusal(), Some(REFUSED_RESIDUAL));
            assert!(c.take().is_none(), "no start kept");
        }
        for de in [0.0, 2e-8, f64::NAN] {
            let st = cut(1e-4, 2e-6, de);
            assert_eq!(worth_continuing(&st), Err(REFUSED_ENERGY), "ΔE {de}");
        }
        // a refusal is forgotten by the next solve
        let mut c = DescentContinuation::new(4);
        assert!(!c.keep(&cut(2.378, 377.5, -5.51), 0.1, &[1.0]));
        assert!(!c.keep(&stats(NewtonStatus::Converged), 0.1, &[1.0]));
        assert_eq!(c.refusal(), None);
    }
}
