//! The limit of large indentation, Δ ≫ 1 (SI section "Analytical results in the limit of
//! large indentations"; main text eqs. (10) [FTout], (11) [FT_C], (12) [FTforcelaw], (13) [FTin], (14) [UniversalShape],
//! FTUgas). Every constant is computed here from its defining equation.
//!
//! # The outer constants λ_O, μ and F/Δ
//!
//! With `ξ = ρ/Δ^{1/2}`, `C = μΔ^{1/2}`, `L_O = λΔ^{1/2}`, the annulus shape is
//! `ω = Z/Δ = −1 + bξ + ξ²/2 − ξ³/(6μ)` with `b = F/(2πμΔ)` (SI eq. (66) [Z0Prof]). The outer
//! tensile region imposes `ω(λ) = ω'(λ) = 0` at leading order, which give
//! `F/(2πΔ) = λ(λ − 2μ)/2` (SI eq. (53) [F]) and `μ = 2λ³/[3(2 + λ²)]` (SI eq. (54) [mu]). The closure
//! condition loses its logarithm at leading order (SI eq. (64) [DispCancel]):
//! `∫_0^λ (ω'²/2 − ξω') dξ = 0`, which fixes λ. We solve that integral condition by Simpson
//! quadrature and Brent's method ([`lambda_outer`]); the SI states that it reduces to
//! `λ⁴ + 24λ² − 36 = 0`, whose root `λ = [6(√5 − 2)]^{1/2}` (the SI misprints it without the
//! square root) a test compares with.
//!
//! # The inner core: A, f and λ_I
//!
//! In the core `0 < ρ < L_I` the SI reduces compatibility to `Φ'' = −f²/(8Φ²)` on
//! `0 < η < 1` with `Φ(0) = 0`, `Φ(1) = 1`, `Φ'(1) = 1/2`. Its first integral is
//! `Φ' = (f/2)((1 + AΦ)/Φ)^{1/2}` with `(1 + A)^{1/2} = 1/f`, and the condition at `η = 0`
//! is
//!
//! ```text
//!   A / (2(1 + A)^{1/2}) = (1 + A)^{1/2} − A^{-1/2} asinh A^{1/2}.
//! ```
//!
//! The root has `A < 0`, where `A^{-1/2} asinh A^{1/2}` is continued analytically: with
//! `A = −β`, `A^{1/2} = i β^{1/2}` and `asinh(iβ^{1/2}) = i asin β^{1/2}`, so the term is
//! `asin(β^{1/2})/β^{1/2}`, real for `0 < β < 1`. Then `λ_I = f² μ³ / [F/(2πΔ)]²`
//! (SI eq. (55) [lamI]).
//!
//! # The gas work
//!
//! `U_gas = p ΔV = 2π p ∫ r |ζ̄| dr` (main text eq. (19) [FTUgas]): in units of `p R δ²` it is
//! `2π |∫_0^λ ξ ω dξ|`; mirror buckling (`ω = −1 + ξ²` on `ξ < 1`) gives `π/2`.

use crate::quadrature::simpson;
use crate::roots::brent_infallible;
use serde::Serialize;
use std::f64::consts::PI;

/// The root of `f` on `[a, b]` by Brent's method to 1e-15. The brackets below are fixed
/// and hold one sign change of their defining equations (tested), so no input can make
/// this fail.
fn root(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    brent_infallible(f, a, b, 1e-15, 200)
        .expect("the fixed bracket holds a sign change")
        .x
}

/// `μ(λ) = 2λ³/[3(2 + λ²)]` (SI eq. (54) [mu]).
pub fn mu_of(lambda: f64) -> f64 {
    2.0 * lambda.powi(3) / (3.0 * (2.0 + lambda * lambda))
}

/// `F/(2πΔ) = λ(λ − 2μ)/2` (SI eq. (53) [F]).
pub fn force_factor(lambda: f64) -> f64 {
    let mu = mu_of(lambda);
    lambda * (lambda - 2.0 * mu) / 2.0
}

/// The leading-order annulus shape `ω(ξ) = Z/Δ` in `ξ = ρ/Δ^{1/2}` for given λ, and its
/// slope.
pub fn shape(lambda: f64, xi: f64) -> (f64, f64) {
    let mu = mu_of(lambda);
    let b = force_factor(lambda) / mu;
    (
        -1.0 + b * xi + 0.5 * xi * xi - xi.powi(3) / (6.0 * mu),
        b + xi - xi * xi / (2.0 * mu),
    )
}

/// λ_O from the leading-order closure `∫_0^λ (ω'²/2 − ξω') dξ = 0`.
pub fn lambda_outer() -> f64 {
    let closure = |lambda: f64| {
        simpson(
            |xi| {
                let (_, d) = shape(lambda, xi);
                0.5 * d * d - xi * d
            },
            0.0,
            lambda,
            2000,
        )
    };
    root(closure, 0.5, 2.0)
}

/// The core constant A (< 0), root of `A/(2√(1+A)) = √(1+A) − A^{-1/2} asinh A^{1/2}`, with
/// the analytic continuation of the last term for A < 0.
pub fn core_a() -> f64 {
    let g = |a: f64| {
        let s = (1.0 + a).sqrt();
        let term = if a < 0.0 {
            let b = -a;
            b.sqrt().asin() / b.sqrt()
        } else if a > 0.0 {
            a.sqrt().asinh() / a.sqrt()
        } else {
            1.0
        };
        a / (2.0 * s) - s + term
    };
    root(g, -0.99, -0.3)
}

/// All the constants of the large-indentation limit, with the paper's printed values.
#[derive(Debug, Clone, Serialize)]
pub struct Constants {
    pub lambda_outer: f64,
    pub mu: f64,
    /// lim F/Δ (= F/(p R δ)).
    pub stiffness: f64,
    pub core_a: f64,
    pub core_f: f64,
    pub lambda_inner: f64,
    /// Universal shape ζ̄/δ in r/(δR)^{1/2}: coefficients of x, x², x³.
    pub shape_sqrt: [f64; 3],
    /// The same in r/L_O.
    pub shape_outer: [f64; 3],
    /// lim U_gas/(p R δ²).
    pub gas_work: f64,
    /// Mirror buckling's U_gas/(p R δ²).
    pub gas_work_mirror: f64,
}

impl Constants {
    /// Compute them all.
    pub fn compute() -> Self {
        let lambda = lambda_outer();
        let mu = mu_of(lambda);
        let ff = force_factor(lambda);
        let a = core_a();
        let f = 1.0 / (1.0 + a).sqrt();
        let lambda_inner = f * f * mu.powi(3) / (ff * ff);
        let b = ff / mu;
        let gas = 2.0 * PI * simpson(|xi| xi * shape(lambda, xi).0, 0.0, lambda, 2000).abs();
        let mirror = 2.0 * PI * simpson(|xi| xi * (-1.0 + xi * xi), 0.0, 1.0, 2000).abs();
        Constants {
            lambda_outer: lambda,
            mu,
            stiffness: 2.0 * PI * ff,
            core_a: a,
            core_f: f,
            lambda_inner,
            shape_sqrt: [b, 0.5, 1.0 / (6.0 * mu)],
            shape_outer: [
                b * lambda,
                0.5 * lambda * lambda,
                lambda.powi(3) / (6.0 * mu),
            ],
            gas_work: gas,
            gas_work_mirror: mirror,
        }
    }
}

/// The asymptotes of the wrinkled shell at depth Δ (main text eqs. (10) [FTout], (13) [FTin], (11) [FT_C],
/// FTforcelaw): `(L_I, L_O, C, F)`.
pub fn asymptotes(c: &Constants, delta: f64) -> (f64, f64, f64, f64) {
    (
        c.lambda_inner / delta.sqrt(),
        c.lambda_outer * delta.sqrt(),
        c.mu * delta.sqrt(),
        c.stiffness * delta,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closure_root_is_the_quartic_root() {
        let l = lambda_outer();
        // λ⁴ + 24λ² − 36 = 0 ⇒ λ² = 6(√5 − 2).
        assert!((l * l - 6.0 * (5f64.sqrt() - 2.0)).abs() < 1e-12, "λ = {l}");
        assert!((l.powi(4) + 24.0 * l * l - 36.0).abs() < 1e-10);
    }

    #[test]
    fn constants_match_the_paper() {
        let c = Constants::compute();
        // Values and the precision the paper prints them to.
        let cases = [
            (c.lambda_outer, 1.19013, 1e-5),
            (c.mu, 0.328944, 1e-6),
            (c.stiffness, 1.990001, 1e-6),
            (c.core_a, -0.696529, 1e-6),
            (c.core_f, 1.81527, 1e-5),
            (c.lambda_inner, 1.16923, 1e-5),
            (c.shape_sqrt[0], 0.963, 1e-3),
            (c.shape_sqrt[2], 0.507, 1e-3),
            (c.shape_outer[0], 1.146, 1e-3),
            (c.shape_outer[1], 0.708, 1e-3),
            (c.shape_outer[2], 0.854, 1e-3),
            (c.gas_work, 0.995, 1e-3),
        ];
        for (got, paper, prec) in cases {
            assert!(
                (got - paper).abs() <= 0.5 * prec + 1e-12,
                "{got} vs {paper}"
            );
        }
        assert!((c.gas_work_mirror - PI / 2.0).abs() < 1e-12);
        // dU_gas/dδ = F: the gas work is half the stiffness (U = ½kδ²).
        assert!((c.gas_work - c.stiffness / 2.0).abs() < 1e-6);
    }

    #[test]
    fn shape_meets_the_outer_region_flat() {
        let l = lambda_outer();
        let (z, dz) = shape(l, l);
        assert!(z.abs() < 1e-12 && dz.abs() < 1e-12);
    }
}
