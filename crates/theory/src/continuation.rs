//! Natural-parameter continuation: the one driver every model uses, with one failure policy.
//!
//! Two levels, both here:
//!
//! - [`march`] reaches a target value of the prescribed quantity (a depth, a force, or a
//!   parameter such as τ) from a solution at another value, in geometric steps `v → v·q`.
//!   **Failure policy:** after a success `ln q` grows by 20 %, up to `ln q_max`; after a
//!   failed step `ln q` is halved and the step retried from the last success; when `q` falls
//!   below [`MIN_FACTOR`] (1.001), the march stops and returns the last error. Bad input
//!   ([`TheoryError::OutOfRange`]) is returned at once: no smaller step can cure it. The
//!   models call it inside `solve` when a direct solve from the guess fails.
//! - [`sweep`] solves at a list of depths in the given order, each solution the guess of the
//!   next (so each depth may itself be reached by a [`march`]). **Failure policy:** the first
//!   depth that still fails ends the sweep; the solutions so far and that depth's error are
//!   returned ([`Sweep`]).

use crate::model::Model;
use crate::TheoryError;

/// The smallest step factor `q` of a [`march`]: below it, the march gives up.
pub const MIN_FACTOR: f64 = 1.001;

/// March from `start` (at the value `value(&start)`) to `target` in geometric steps of at
/// most `max_factor`, calling `step(current, next_value)` for each step (see the module
/// documentation for the step control and the failure policy).
pub fn march<S>(
    start: S,
    target: f64,
    max_factor: f64,
    value: impl Fn(&S) -> f64,
    mut step: impl FnMut(&S, f64) -> Result<S, TheoryError>,
) -> Result<S, TheoryError> {
    let mut cur = start;
    let mut factor = max_factor;
    loop {
        let v0 = value(&cur);
        if (v0 - target).abs() <= 1e-12 * target.abs() {
            return Ok(cur);
        }
        let next = if target > v0 {
            (v0 * factor).min(target)
        } else {
            (v0 / factor).max(target)
        };
        match step(&cur, next) {
            Ok(s) => {
                cur = s;
                factor = (factor.ln() * 1.2).exp().min(max_factor);
            }
            Err(e @ TheoryError::OutOfRange { .. }) => return Err(e),
            Err(e) => {
                factor = factor.sqrt();
                if factor < MIN_FACTOR {
                    return Err(e);
                }
            }
        }
    }
}

/// The result of a [`sweep`]: the solutions at the depths reached, in order, and the error
/// at the first depth that failed (the sweep stops there).
#[derive(Debug, Clone)]
pub struct Sweep<S> {
    /// Solutions at `deltas[..solutions.len()]`.
    pub solutions: Vec<S>,
    /// The depth that failed and why; `None` when every depth was solved.
    pub failure: Option<(f64, TheoryError)>,
}

impl<S> Sweep<S> {
    /// All the solutions, or the error of the depth that failed.
    pub fn into_result(self) -> Result<Vec<S>, TheoryError> {
        match self.failure {
            None => Ok(self.solutions),
            Some((_, e)) => Err(e),
        }
    }
}

/// The solutions as `Ok`, followed by the failure as one `Err` when there is one: a sweep
/// can be collected into `Result<Vec<_>, _>` or zipped with its depths.
impl<S> IntoIterator for Sweep<S> {
    type Item = Result<S, TheoryError>;
    type IntoIter = std::iter::Chain<
        std::iter::Map<std::vec::IntoIter<S>, fn(S) -> Result<S, TheoryError>>,
        std::option::IntoIter<Result<S, TheoryError>>,
    >;
    fn into_iter(self) -> Self::IntoIter {
        let ok: fn(S) -> Result<S, TheoryError> = Ok;
        self.solutions
            .into_iter()
            .map(ok)
            .chain(self.failure.map(|(_, e)| Err(e)))
    }
}

/// Solve `model` at each depth of `deltas` in turn (see the module documentation).
pub fn sweep<M: Model>(model: &M, deltas: &[f64]) -> Sweep<M::Solution> {
    sweep_from(model, deltas, None, |_, _| {})
}

/// [`sweep`] from a first guess `start` (or none), calling `observe(i, solution)` after each
/// depth `deltas[i]` is solved (for progress reports).
pub fn sweep_from<M: Model>(
    model: &M,
    deltas: &[f64],
    start: Option<&M::Solution>,
    mut observe: impl FnMut(usize, &M::Solution),
) -> Sweep<M::Solution> {
    let mut solutions: Vec<M::Solution> = Vec::with_capacity(deltas.len());
    for (i, &d) in deltas.iter().enumerate() {
        let guess = solutions.last().or(start);
        match model.solve_depth(d, guess) {
            Ok(s) => {
                observe(i, &s);
                solutions.push(s);
            }
            Err(e) => {
                return Sweep {
                    solutions,
                    failure: Some((d, e)),
                }
            }
        }
    }
    Sweep {
        solutions,
        failure: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A step that fails when it is longer than a factor 1.1 reaches the target with
    /// halved steps; one that always fails gives up with its error after the halvings
    /// that take the factor below 1.001.
    #[test]
    fn march_halves_steps_then_gives_up() {
        let mut calls = 0;
        let r = march(
            1.0,
            10.0,
            1.5,
            |&v| v,
            |&v, next| {
                calls += 1;
                if next / v > 1.1 {
                    Err(TheoryError::NotApplicable("too long".into()))
                } else {
                    Ok(next)
                }
            },
        );
        assert_eq!(r.expect("reaches the target"), 10.0);
        let mut failures = 0;
        let r = march(
            1.0,
            10.0,
            1.5,
            |&v| v,
            |_, _| {
                failures += 1;
                Err::<f64, _>(TheoryError::NotApplicable("never".into()))
            },
        );
        assert!(r.is_err());
        // ln 1.5 / 2^k < ln 1.001 first at k = 9.
        assert_eq!(failures, 9);
        // Bad input is not retried.
        let mut tries = 0;
        let r = march(
            1.0,
            10.0,
            1.5,
            |&v| v,
            |_, _| {
                tries += 1;
                Err::<f64, _>(TheoryError::OutOfRange {
                    name: "x",
                    value: -1.0,
                    range: "(0, ∞)",
                })
            },
        );
        assert!(r.is_err() && tries == 1);
    }
}
