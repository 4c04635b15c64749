//! Load stepping that adapts to the Newton count: the depth increment the next solve of a
//! load step starts with, from the cost of the last accepted solve.
//!
//! * halved after a slow solve (more than [`ADAPT_SLOW`] iterations that also needed more
//!   than [`ADAPT_SLOW_FACTORIZATIONS`] numeric factorizations), unless the last halving did
//!   not cut the count by a quarter: on the wrinkled branch the count can be set by the
//!   pattern's rearrangement rather than by the increment. Measured on the 66.5k-node
//!   τ = 52.5 run (`examples/tau52_d15_66k.toml`) past its secondary bifurcation at
//!   Δ ≈ 11.5: 8–15 iterations at every increment from 5.9e-4 m down to the floor 3.7e-5 m,
//!   where the run crawled at 0.008 in Δ per solve. Halving then doubles the cost per unit of
//!   depth and buys nothing, so the increment goes back to the one before and is not halved
//!   below it until a solve fails or a fast one resets the memory;
//! * doubled after a fast solve (at most [`ADAPT_FAST`] iterations), a cheap one (at most
//!   [`ADAPT_CHEAP_ITERATIONS`] iterations, [`ADAPT_CHEAP_FACTORIZATIONS`] factorizations and
//!   no shift: its directions came from CG on the held factor, see [`crate::inexact_newton`]),
//!   or one that is not slow at under a quarter of the load step (an increment left small by
//!   earlier trouble grows back);
//! * kept otherwise. Never below `load step / 2^max_halvings`, never above the load step
//!   (the caller's clamps).

use crate::solver::NewtonStats;

/// Newton iterations above which the next load increment is halved.
pub const ADAPT_SLOW: usize = 10;
/// Numeric factorizations a solve of more than `ADAPT_SLOW` iterations must also have needed
/// for the next increment to be halved.
pub const ADAPT_SLOW_FACTORIZATIONS: usize = 3;
/// Newton iterations at or below which the next load increment is doubled.
pub const ADAPT_FAST: usize = 4;
/// A solve of at most this many Newton iterations that needed at most
/// `ADAPT_CHEAP_FACTORIZATIONS` numeric factorizations is cheap as well: the next increment
/// doubles.
pub const ADAPT_CHEAP_ITERATIONS: usize = 8;
/// See `ADAPT_CHEAP_ITERATIONS`: the certificate and at most three refactorizations
/// (measured on the 66.5k-node wrinkle mesh at τ = 52.5: wrinkled solves of 6–9 iterations
/// with 3–4 factorizations and ~50 CG iterations, ~55 CPU-s each; with a limit of 2 they
/// never doubled, and the load steps after the onset bisection were taken in 3/8 pieces).
pub const ADAPT_CHEAP_FACTORIZATIONS: usize = 4;

/// The memory of the increment policy across the solves of a run.
#[derive(Clone, Debug, Default)]
pub struct LoadStepping {
    /// the Newton count of the slow solve after which the increment was last halved
    halved_after: Option<usize>,
    /// the increment below which a slow solve no longer halves it (0: no such floor)
    slow_floor: f64,
}

impl LoadStepping {
    /// The increment after an accepted solve with statistics `stats` that advanced the depth
    /// by `used` within a load step of `step_len` (before the caller's clamps).
    pub fn next_increment(&mut self, stats: &NewtonStats, used: f64, step_len: f64) -> f64 {
        let n = stats.iterations;
        let cheap = n <= ADAPT_CHEAP_ITERATIONS
            && stats.factorizations <= ADAPT_CHEAP_FACTORIZATIONS
            && stats.shifts == 0;
        // slow: many iterations that also cost factorizations (CG iterations on the held
        // factor are cheap beside a factorization of the wrinkle mesh)
        let slow = n > ADAPT_SLOW && stats.factorizations > ADAPT_SLOW_FACTORIZATIONS;
        if slow && self.halved_after.is_some_and(|n0| 4 * n >= 3 * n0) {
            // the halved increment cost as many iterations: back to the one before, and no
            // halving below it
            self.slow_floor = self.slow_floor.max(2.0 * used);
            self.halved_after = None;
        }
        if !slow {
            self.halved_after = None;
            if n <= ADAPT_FAST || cheap {
                self.slow_floor = 0.0;
            }
        }
        if slow && used < self.slow_floor {
            self.slow_floor
        } else if slow && 0.5 * used >= self.slow_floor {
            self.halved_after = Some(n);
            0.5 * used
        } else if slow {
            used
        } else if n <= ADAPT_FAST || cheap || used < 0.25 * step_len {
            2.0 * used
        } else {
            used
        }
    }

    /// A solve failed and its increment was halved: that was the increment's doing, so
    /// halving after slow solves is useful again.
    pub fn failed(&mut self) {
        self.slow_floor = 0.0;
        self.halved_after = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::NewtonStatus;

    fn solve(iterations: usize, factorizations: usize) -> NewtonStats {
        NewtonStats {
            status: NewtonStatus::Stagnated,
            iterations,
            residual: 1e-7,
            shifts: 0,
            factorizations,
            stable: true,
            cg_iterations: 0,
            causes: Default::default(),
            pin_force: 0.0,
            stable_only_pinned: false,
            energy_change: 0.0,
            start_residual: 0.0,
        }
    }

    #[test]
    fn halving_that_cuts_the_count_goes_on() {
        let mut p = LoadStepping::default();
        let mut inc = 1.0;
        // a count that falls with the increment (Newton's count of a smooth branch)
        for n in [24, 17, 12] {
            inc = p.next_increment(&solve(n, 6), inc, 1.0);
        }
        assert_eq!(inc, 0.125);
    }

    #[test]
    fn halving_that_does_not_cut_the_count_stops() {
        // the 66.5k-node run past Δ ≈ 11.5: the same count at every increment
        let mut p = LoadStepping::default();
        let mut incs = vec![];
        let mut inc = 0.25;
        for _ in 0..6 {
            inc = p.next_increment(&solve(12, 7), inc, 1.0);
            incs.push(inc);
        }
        // one halving, the count stays: back to the increment before, and kept there
        assert_eq!(incs, vec![0.125, 0.25, 0.25, 0.25, 0.25, 0.25]);
        // a failed solve makes halving useful again
        p.failed();
        assert_eq!(p.next_increment(&solve(12, 7), 0.125, 1.0), 0.0625);
    }

    #[test]
    fn small_increments_that_are_not_slow_grow_back() {
        let mut p = LoadStepping::default();
        // neither slow nor cheap (9 iterations, 6 factorizations): the old rule kept 1/64
        // of the load step for ever
        assert_eq!(p.next_increment(&solve(9, 6), 1.0 / 64.0, 1.0), 1.0 / 32.0);
        assert_eq!(p.next_increment(&solve(9, 6), 0.5, 1.0), 0.5);
        assert_eq!(p.next_increment(&solve(3, 1), 0.5, 1.0), 1.0);
    }
}
