//! Natural-parameter continuation in the indentation depth, with step control.
//!
//! Each model solves at a new depth from the solution at the last one. Steps are geometric
//! (`Δ → Δ·q`), grow by 20 % after a success up to `max_factor`, and are halved (in `ln q`)
//! after a failure; the march gives up, with the last error, when the step falls below
//! `q = 1.001`.

use crate::TheoryError;

/// March from `start` (at depth `depth(&start)`) to `target`.
pub fn march<S>(
    start: S,
    target: f64,
    max_factor: f64,
    depth: impl Fn(&S) -> f64,
    mut step: impl FnMut(&S, f64) -> Result<S, TheoryError>,
) -> Result<S, TheoryError> {
    let mut cur = start;
    let mut factor = max_factor;
    loop {
        let d0 = depth(&cur);
        if (d0 - target).abs() <= 1e-12 * target.abs() {
            return Ok(cur);
        }
        let next = if target > d0 {
            (d0 * factor).min(target)
        } else {
            (d0 / factor).max(target)
        };
        match step(&cur, next) {
            Ok(s) => {
                cur = s;
                factor = (factor.ln() * 1.2).exp().min(max_factor);
            }
            Err(e) => {
                factor = factor.sqrt();
                if factor < 1.001 {
                    return Err(e);
                }
            }
        }
    }
}

/// Solve at each depth in turn, every solution the guess of the next (a failed depth is
/// reported and skipped: the next starts from the last success).
pub fn sweep<S: Clone>(
    deltas: &[f64],
    mut solve: impl FnMut(f64, Option<&S>) -> Result<S, TheoryError>,
) -> Vec<Result<S, TheoryError>> {
    let mut out: Vec<Result<S, TheoryError>> = Vec::with_capacity(deltas.len());
    let mut last: Option<S> = None;
    for &d in deltas {
        let r = solve(d, last.as_ref());
        if let Ok(s) = &r {
            last = Some(s.clone());
        }
        out.push(r);
    }
    out
}
