//! The onset of hoop compression in an axisymmetric model (main text: "Above a critical
//! value, Δ > Δ_c ≈ 2.52, the hoop stress becomes compressive, beginning a distance
//! r_c ≈ 0.58 ℓ_p from the indenter"; Vella et al. 2011), and the compressive annulus past it.
//!
//! `h(Δ) = min_ρ σ_θθ(ρ; Δ)` ([`ModelSolution::hoop_minimum`]) decreases through zero at
//! Δ_c; [`crate::roots::brent`] finds the root (each evaluation a solve, warm-started from the
//! last), and ρ_c is where the minimum sits there. The one function [`hoop_stress_onset`]
//! serves the membrane shell (a known bracket) and the shell with bending (a bracket found
//! by stepping in Δ). Beyond Δ_c the compressive annulus `[ρ₁, ρ₂]` is bracketed around
//! the minimum and its ends found by the same root finder on the interpolant
//! ([`compressive_zone`]).
//!
//! This is the *hoop-stress* onset: where wrinkling may start. The linear-stability onset
//! (issue 12) lies above it at finite τ; [`crate::curve`] takes either.

use crate::model::{Model, ModelSolution};
use crate::roots::{brent_bracketed, RootError};
use crate::TheoryError;

/// Where the hoop stress of an axisymmetric model first vanishes (of the membrane shell
/// unless another solution type is named).
#[derive(Debug, Clone)]
pub struct Onset<S = crate::membrane::MembraneSolution> {
    /// Δ_c.
    pub delta_c: f64,
    /// ρ_c = r_c/ℓ_p.
    pub rho_c: f64,
    /// F at Δ_c.
    pub force_c: f64,
    /// The solution at Δ_c.
    pub solution: S,
    /// Solves spent by the search.
    pub evaluations: usize,
}

/// How the root of `min σ_θθ(Δ)` is bracketed.
#[derive(Debug, Clone, Copy)]
pub enum Bracket {
    /// A bracket `[a, b]` known to hold the root; the first solve, at `start`, is the warm
    /// start of the one at `a`.
    Known { start: f64, a: f64, b: f64 },
    /// Step from the depth `from` by factors `factor` until the hoop stress turns
    /// compressive, up to `up_to`.
    Search { from: f64, factor: f64, up_to: f64 },
}

fn root_error(e: RootError<TheoryError>) -> TheoryError {
    match e {
        RootError::Evaluation(e) => e,
        RootError::NoSignChange { a, b, fa, fb } => TheoryError::NotApplicable(format!(
            "the onset of hoop compression is not in [Δ = {a}, {b}]: min σ_θθ = {fa}, {fb} there"
        )),
        RootError::MaxIterations { iterations, x, fx } => TheoryError::NotApplicable(format!(
            "the onset search did not converge in {iterations} iterations (Δ = {x}, min σ_θθ = {fx})"
        )),
    }
}

/// Δ_c, ρ_c and F_c of `model`, Δ found to `xtol` by Brent's method.
pub fn hoop_stress_onset<M: Model>(
    model: &M,
    bracket: Bracket,
    xtol: f64,
) -> Result<Onset<M::Solution>, TheoryError> {
    let mut evaluations = 0;
    let (mut last, lo, hi) = match bracket {
        Bracket::Known { start, a, b } => {
            let mut last = model.solve_depth(start, None)?;
            evaluations += 1;
            let mut h = |d: f64| -> Result<f64, TheoryError> {
                let s = model.solve_depth(d, Some(&last))?;
                evaluations += 1;
                let v = s.hoop_minimum().0;
                last = s;
                Ok(v)
            };
            let (fa, fb) = (h(a)?, h(b)?);
            (last, (a, fa), (b, fb))
        }
        Bracket::Search {
            from,
            factor,
            up_to,
        } => {
            let mut lo = model.solve_depth(from, None)?;
            evaluations += 1;
            if lo.hoop_minimum().0 <= 0.0 {
                return Err(TheoryError::NotApplicable(format!(
                    "the hoop stress of {} is already compressive at Δ = {from} (min σ_θθ = {})",
                    model.name(),
                    lo.hoop_minimum().0
                )));
            }
            loop {
                let next = model.solve_depth(lo.depth() * factor, Some(&lo))?;
                evaluations += 1;
                let h = next.hoop_minimum().0;
                if h <= 0.0 {
                    let a = (lo.depth(), lo.hoop_minimum().0);
                    break (next.clone(), a, (next.depth(), h));
                }
                if next.depth() > up_to {
                    return Err(TheoryError::NotApplicable(format!(
                        "the hoop stress of {} stays tensile up to Δ = {up_to}",
                        model.name()
                    )));
                }
                lo = next;
            }
        }
    };
    let root = brent_bracketed(
        |d: f64| -> Result<f64, TheoryError> {
            let s = model.solve_depth(d, Some(&last))?;
            evaluations += 1;
            let v = s.hoop_minimum().0;
            last = s;
            Ok(v)
        },
        lo,
        hi,
        xtol,
        200,
    )
    .map_err(root_error)?;
    let delta_c = root.x;
    let solution = model.solve_depth(delta_c, Some(&last))?;
    let (_, rho_c) = solution.hoop_minimum();
    Ok(Onset {
        delta_c,
        rho_c,
        force_c: solution.force(),
        solution,
        evaluations: evaluations + 1,
    })
}

/// The point between `pos` (where `hoop` is tensile) and `neg` (where it is compressive)
/// where it vanishes, by Brent's method to `xtol`.
pub(crate) fn sign_change(hoop: impl Fn(f64) -> f64, pos: f64, neg: f64, xtol: f64) -> Option<f64> {
    brent_bracketed(
        |r| Ok::<f64, std::convert::Infallible>(hoop(r)),
        (pos, hoop(pos)),
        (neg, hoop(neg)),
        xtol,
        200,
    )
    .ok()
    .map(|r| r.x)
}

/// The compressive annulus of a hoop stress `hoop(ρ)` with its minimum at `rho_min`, found by
/// stepping out from the minimum (σ_θθ → +∞ at the indenter and → 1/2 far away) up to
/// `rho_max`; `None` when the minimum is not negative or the annulus does not close by then.
pub fn compressive_zone(
    hoop: impl Fn(f64) -> f64,
    (hmin, rho_min): (f64, f64),
    rho_max: f64,
) -> Option<(f64, f64)> {
    if hmin >= 0.0 {
        return None;
    }
    let mut lo = rho_min;
    while hoop(lo) < 0.0 {
        lo *= 0.5;
    }
    let mut hi = rho_min;
    while hoop(hi) < 0.0 {
        hi = hi * 1.5 + 0.1;
        if hi > rho_max {
            return None;
        }
    }
    let xtol = 1e-14 * (1.0 + rho_min);
    Some((
        sign_change(&hoop, lo, rho_min, xtol)?,
        sign_change(&hoop, hi, rho_min, xtol)?,
    ))
}
