//! Problems with closed-form solutions, for tests and benchmarks.
//!
//! The first six are those of scipy's test suite for `solve_bvp`
//! (`scipy/integrate/tests/test_bvp.py`), with the same intervals, boundary conditions and
//! initial guesses; Bratu's problem is the classical one with two solution branches.
//! Each offers its exact solution, so that errors are measured against independent truth.

use crate::{BvpProblem, Guess};
use std::f64::consts::PI;

/// A reference problem: the problem, its interval, its initial guess and its exact solution.
pub trait Reference: BvpProblem {
    /// A short name (the same as the scipy peer's in `bench/`).
    fn name(&self) -> &'static str;
    /// The initial guess of scipy's test.
    fn guess(&self) -> Guess;
    /// The exact first component at `x`.
    fn exact(&self, x: f64) -> f64;
    /// The exact parameters, if any.
    fn exact_parameters(&self) -> Vec<f64> {
        vec![]
    }
}

fn linspace(a: f64, b: f64, m: usize) -> Vec<f64> {
    (0..m)
        .map(|i| a + (b - a) * i as f64 / (m - 1) as f64)
        .collect()
}

/// `y'' = y`, `y(0) = 1`, `y(1) = 0`: `y = (e^{-x} - e^{x-2}) / (1 - e^{-2})`.
pub struct Exponential {
    pub analytic: bool,
}

impl BvpProblem for Exponential {
    fn dimension(&self) -> usize {
        2
    }
    fn rhs(&self, _x: f64, y: &[f64], _p: &[f64], f: &mut [f64]) {
        f[0] = y[1];
        f[1] = y[0];
    }
    fn rhs_jacobian(&self, _x: f64, _y: &[f64], _p: &[f64], j: &mut [f64], _: &mut [f64]) -> bool {
        if self.analytic {
            j.copy_from_slice(&[0.0, 1.0, 1.0, 0.0]);
        }
        self.analytic
    }
    fn bc(&self, ya: &[f64], yb: &[f64], _p: &[f64], g: &mut [f64]) {
        g[0] = ya[0] - 1.0;
        g[1] = yb[0];
    }
    fn bc_jacobian(
        &self,
        _: &[f64],
        _: &[f64],
        _: &[f64],
        a: &mut [f64],
        b: &mut [f64],
        _: &mut [f64],
    ) -> bool {
        if self.analytic {
            a.copy_from_slice(&[1.0, 0.0, 0.0, 0.0]);
            b.copy_from_slice(&[0.0, 0.0, 1.0, 0.0]);
        }
        self.analytic
    }
}

impl Reference for Exponential {
    fn name(&self) -> &'static str {
        "exp"
    }
    fn guess(&self) -> Guess {
        Guess::from_fn(linspace(0.0, 1.0, 5), vec![], |_| vec![0.0, 0.0])
    }
    fn exact(&self, x: f64) -> f64 {
        ((-x).exp() - (x - 2.0).exp()) / (1.0 - (-2.0f64).exp())
    }
}

/// Sturm–Liouville: `y'' = -k² y`, `y(0) = y(π) = 0`, `y'(0) = k`, with `k` unknown; from
/// the guess `k = 0.5` the solution is `k = 1`, `y = sin x`.
pub struct SturmLiouville {
    pub analytic: bool,
}

impl BvpProblem for SturmLiouville {
    fn dimension(&self) -> usize {
        2
    }
    fn parameters(&self) -> usize {
        1
    }
    fn rhs(&self, _x: f64, y: &[f64], p: &[f64], f: &mut [f64]) {
        f[0] = y[1];
        f[1] = -p[0] * p[0] * y[0];
    }
    fn rhs_jacobian(&self, _x: f64, y: &[f64], p: &[f64], j: &mut [f64], jp: &mut [f64]) -> bool {
        if self.analytic {
            j.copy_from_slice(&[0.0, 1.0, -p[0] * p[0], 0.0]);
            jp.copy_from_slice(&[0.0, -2.0 * p[0] * y[0]]);
        }
        self.analytic
    }
    fn bc(&self, ya: &[f64], yb: &[f64], p: &[f64], g: &mut [f64]) {
        g[0] = ya[0];
        g[1] = yb[0];
        g[2] = ya[1] - p[0];
    }
    fn bc_jacobian(
        &self,
        _: &[f64],
        _: &[f64],
        _: &[f64],
        a: &mut [f64],
        b: &mut [f64],
        p: &mut [f64],
    ) -> bool {
        if self.analytic {
            a.copy_from_slice(&[1.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
            b.copy_from_slice(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
            p.copy_from_slice(&[0.0, 0.0, -1.0]);
        }
        self.analytic
    }
}

impl Reference for SturmLiouville {
    fn name(&self) -> &'static str {
        "sturm_liouville"
    }
    fn guess(&self) -> Guess {
        Guess::from_fn(linspace(0.0, PI, 5), vec![0.5], |_| vec![1.0, 1.0])
    }
    fn exact(&self, x: f64) -> f64 {
        x.sin()
    }
    fn exact_parameters(&self) -> Vec<f64> {
        vec![1.0]
    }
}

/// Emden's equation `y'' + (2/x) y' + y⁵ = 0`, `y'(0) = 0`, `y(1) = √(3/4)`, written with the
/// singular term `S = [[0, 0], [0, -2]]`: `y = (1 + x²/3)^{-1/2}`.
pub struct Emden {
    pub analytic: bool,
}

impl BvpProblem for Emden {
    fn dimension(&self) -> usize {
        2
    }
    fn rhs(&self, _x: f64, y: &[f64], _p: &[f64], f: &mut [f64]) {
        f[0] = y[1];
        f[1] = -y[0].powi(5);
    }
    fn rhs_jacobian(&self, _x: f64, y: &[f64], _p: &[f64], j: &mut [f64], _: &mut [f64]) -> bool {
        if self.analytic {
            j.copy_from_slice(&[0.0, 1.0, -5.0 * y[0].powi(4), 0.0]);
        }
        self.analytic
    }
    fn bc(&self, ya: &[f64], yb: &[f64], _p: &[f64], g: &mut [f64]) {
        g[0] = ya[1];
        g[1] = yb[0] - 0.75f64.sqrt();
    }
    fn singular_term(&self) -> Option<Vec<f64>> {
        Some(vec![0.0, 0.0, 0.0, -2.0])
    }
}

impl Reference for Emden {
    fn name(&self) -> &'static str {
        "emden"
    }
    fn guess(&self) -> Guess {
        Guess::from_fn(linspace(0.0, 1.0, 10), vec![], |_| {
            vec![0.75f64.sqrt(), 1e-4]
        })
    }
    fn exact(&self, x: f64) -> f64 {
        (1.0 + x * x / 3.0).powf(-0.5)
    }
}

/// The shock layer `ε y'' + x y' = -ε π² cos πx - πx sin πx` on `[-1, 1]`, `y(-1) = -2`,
/// `y(1) = 0`, `ε = 10⁻³`: `y = cos πx + erf(x/√(2ε)) / erf(1/√(2ε))`.
pub struct Shock {
    pub eps: f64,
}

impl BvpProblem for Shock {
    fn dimension(&self) -> usize {
        2
    }
    fn rhs(&self, x: f64, y: &[f64], _p: &[f64], f: &mut [f64]) {
        let e = self.eps;
        let (sin, cos) = (PI * x).sin_cos();
        f[0] = y[1];
        f[1] = -(x * y[1] + e * PI * PI * cos + PI * x * sin) / e;
    }
    fn rhs_jacobian(&self, x: f64, _y: &[f64], _p: &[f64], j: &mut [f64], _: &mut [f64]) -> bool {
        j.copy_from_slice(&[0.0, 1.0, 0.0, -x / self.eps]);
        true
    }
    fn bc(&self, ya: &[f64], yb: &[f64], _p: &[f64], g: &mut [f64]) {
        g[0] = ya[0] + 2.0;
        g[1] = yb[0];
    }
}

impl Reference for Shock {
    fn name(&self) -> &'static str {
        "shock"
    }
    fn guess(&self) -> Guess {
        Guess::from_fn(linspace(-1.0, 1.0, 5), vec![], |_| vec![0.0, 0.0])
    }
    fn exact(&self, x: f64) -> f64 {
        let k = (2.0 * self.eps).sqrt();
        (PI * x).cos() + erf(x / k) / erf(1.0 / k)
    }
}

/// The big problem: `pairs` copies of `u'' = 0`, `u(0) = 0`, `u(1) = 1` (`u = x`), as one
/// system of dimension `2 · pairs` (scipy's test uses 30 pairs).
pub struct Big {
    pub pairs: usize,
}

impl BvpProblem for Big {
    fn dimension(&self) -> usize {
        2 * self.pairs
    }
    fn rhs(&self, _x: f64, y: &[f64], _p: &[f64], f: &mut [f64]) {
        for i in 0..self.pairs {
            f[2 * i] = y[2 * i + 1];
            f[2 * i + 1] = 0.0;
        }
    }
    fn rhs_jacobian(&self, _x: f64, _y: &[f64], _p: &[f64], j: &mut [f64], _: &mut [f64]) -> bool {
        let n = self.dimension();
        j.iter_mut().for_each(|v| *v = 0.0);
        for i in 0..self.pairs {
            j[2 * i * n + 2 * i + 1] = 1.0;
        }
        true
    }
    fn bc(&self, ya: &[f64], yb: &[f64], _p: &[f64], g: &mut [f64]) {
        for i in 0..self.pairs {
            g[i] = ya[2 * i];
            g[self.pairs + i] = yb[2 * i] - 1.0;
        }
    }
}

impl Reference for Big {
    fn name(&self) -> &'static str {
        "big"
    }
    fn guess(&self) -> Guess {
        let n = self.dimension();
        Guess::from_fn(linspace(0.0, 1.0, 5), vec![], |_| vec![0.0; n])
    }
    fn exact(&self, x: f64) -> f64 {
        x
    }
}

/// Nonlinear (Butler–Volmer) boundary conditions on Laplace's equation `φ'' = 0` on
/// `[0, 0.1]`. The solution is the line `φ = c₀ + c₁ x` whose coefficients solve the two
/// boundary conditions; [`NonlinearBc::line`] finds them by Newton's method on those two
/// scalar equations alone (independently of the collocation solver).
pub struct NonlinearBc;

impl NonlinearBc {
    const KAPPA: f64 = 1.64;
    const IO_A: f64 = 0.01;
    const IO_C: f64 = 1.0e-4;
    const V: f64 = 0.5;
    const F: f64 = 38.9;

    fn residuals(phi_a: f64, dphi_a: f64, phi_c: f64, dphi_c: f64) -> [f64; 2] {
        let ha = -phi_a;
        let ia = Self::IO_A * ((Self::F * ha).exp() - (-Self::F * ha).exp());
        let hc = Self::V - phi_c - 1.0;
        let ic = Self::IO_C * ((Self::F * hc).exp() - (-Self::F * hc).exp());
        [ia + Self::KAPPA * dphi_a, ic - Self::KAPPA * dphi_c]
    }

    /// The exact line `(c₀, c₁)`.
    pub fn line() -> (f64, f64) {
        let (mut c0, mut c1) = (0.0, 0.0);
        let res = |c0: f64, c1: f64| Self::residuals(c0, c1, c0 + 0.1 * c1, c1);
        for _ in 0..100 {
            let r = res(c0, c1);
            let h = 1e-7;
            let r0 = res(c0 + h, c1);
            let r1 = res(c0, c1 + h);
            let (a, b, c, d) = (
                (r0[0] - r[0]) / h,
                (r1[0] - r[0]) / h,
                (r0[1] - r[1]) / h,
                (r1[1] - r[1]) / h,
            );
            let det = a * d - b * c;
            let d0 = (d * r[0] - b * r[1]) / det;
            let d1 = (-c * r[0] + a * r[1]) / det;
            c0 -= d0;
            c1 -= d1;
            if d0.abs() + d1.abs() < 1e-15 {
                break;
            }
        }
        (c0, c1)
    }
}

impl BvpProblem for NonlinearBc {
    fn dimension(&self) -> usize {
        2
    }
    fn rhs(&self, _x: f64, y: &[f64], _p: &[f64], f: &mut [f64]) {
        f[0] = y[1];
        f[1] = 0.0;
    }
    fn bc(&self, ya: &[f64], yb: &[f64], _p: &[f64], g: &mut [f64]) {
        let r = Self::residuals(ya[0], ya[1], yb[0], yb[1]);
        g[0] = r[0];
        g[1] = r[1];
    }
}

impl Reference for NonlinearBc {
    fn name(&self) -> &'static str {
        "nonlinear_bc"
    }
    fn guess(&self) -> Guess {
        Guess::from_fn(linspace(0.0, 0.1, 5), vec![], |_| vec![0.0, 0.0])
    }
    fn exact(&self, x: f64) -> f64 {
        let (c0, c1) = Self::line();
        c0 + c1 * x
    }
}

/// Bratu's problem `y'' + λ eʸ = 0`, `y(0) = y(1) = 0`, `λ = 1`:
/// `y = -2 ln[cosh((x - ½) θ/2) / cosh(θ/4)]` with `θ = √(2λ) cosh(θ/4)`, which has two
/// roots (θ ≈ 1.517 on the lower branch, θ ≈ 10.85 on the upper). The guesses
/// `y = a · x(1 - x)` with `a = 0` and `a = 16` pick the lower and upper branch.
pub struct Bratu {
    pub upper: bool,
}

impl Bratu {
    /// The root θ of `θ = √2 cosh(θ/4)` on the branch, by Newton's method.
    pub fn theta(&self) -> f64 {
        let mut t: f64 = if self.upper { 11.0 } else { 1.5 };
        for _ in 0..100 {
            let g = t - 2f64.sqrt() * (t / 4.0).cosh();
            let dg = 1.0 - 2f64.sqrt() / 4.0 * (t / 4.0).sinh();
            let dt = g / dg;
            t -= dt;
            if dt.abs() < 1e-15 * t.abs() {
                break;
            }
        }
        t
    }
}

impl BvpProblem for Bratu {
    fn dimension(&self) -> usize {
        2
    }
    fn rhs(&self, _x: f64, y: &[f64], _p: &[f64], f: &mut [f64]) {
        f[0] = y[1];
        f[1] = -y[0].exp();
    }
    fn rhs_jacobian(&self, _x: f64, y: &[f64], _p: &[f64], j: &mut [f64], _: &mut [f64]) -> bool {
        j.copy_from_slice(&[0.0, 1.0, -y[0].exp(), 0.0]);
        true
    }
    fn bc(&self, ya: &[f64], yb: &[f64], _p: &[f64], g: &mut [f64]) {
        g[0] = ya[0];
        g[1] = yb[0];
    }
}

impl Reference for Bratu {
    fn name(&self) -> &'static str {
        if self.upper {
            "bratu_upper"
        } else {
            "bratu_lower"
        }
    }
    fn guess(&self) -> Guess {
        let a = if self.upper { 16.0 } else { 0.0 };
        Guess::from_fn(linspace(0.0, 1.0, 5), vec![], |x| {
            vec![a * x * (1.0 - x), a * (1.0 - 2.0 * x)]
        })
    }
    fn exact(&self, x: f64) -> f64 {
        let t = self.theta();
        -2.0 * (((x - 0.5) * t / 2.0).cosh() / (t / 4.0).cosh()).ln()
    }
}

/// The error function, to near machine precision: Taylor series for `|x| < 2.5`, continued
/// fraction for the complement beyond (Abramowitz & Stegun 7.1.5 and 7.1.14).
pub fn erf(x: f64) -> f64 {
    let ax = x.abs();
    let v = if ax < 2.5 {
        // erf x = 2/√π Σ (-1)^k x^{2k+1} / (k! (2k+1))
        let mut term = ax;
        let mut sum = ax;
        let x2 = ax * ax;
        let mut k = 0.0;
        while term.abs() > 1e-17 * sum.abs() {
            k += 1.0;
            term *= -x2 / k;
            sum += term / (2.0 * k + 1.0);
        }
        2.0 / PI.sqrt() * sum
    } else {
        // erfc x = e^{-x²}/√π · 1/(x + (1/2)/(x + 1/(x + (3/2)/(x + 2/(x + …)))))
        let mut cf = 0.0;
        for i in (1..=60).rev() {
            cf = (i as f64 / 2.0) / (ax + cf);
        }
        1.0 - (-ax * ax).exp() / PI.sqrt() / (ax + cf)
    };
    v.copysign(x)
}

/// All reference problems, as scipy's test suite sets them up.
pub fn all() -> Vec<Box<dyn Reference>> {
    vec![
        Box::new(Exponential { analytic: true }),
        Box::new(SturmLiouville { analytic: true }),
        Box::new(Emden { analytic: true }),
        Box::new(Shock { eps: 1e-3 }),
        Box::new(Big { pairs: 30 }),
        Box::new(NonlinearBc),
        Box::new(Bratu { upper: false }),
        Box::new(Bratu { upper: true }),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn erf_matches_tabulated_values() {
        // Abramowitz & Stegun table 7.1.
        assert!((erf(0.5) - 0.520_499_877_8).abs() < 1e-10);
        assert!((erf(1.0) - 0.842_700_792_9).abs() < 1e-10);
        assert!((erf(2.0) - 0.995_322_265_0).abs() < 1e-10);
        assert!((erf(3.0) - 0.999_977_909_5).abs() < 1e-10);
        assert!((erf(-1.0) + 0.842_700_792_9).abs() < 1e-10);
    }

    #[test]
    fn bratu_roots_solve_their_equation() {
        for upper in [false, true] {
            let t = Bratu { upper }.theta();
            assert!((t - 2f64.sqrt() * (t / 4.0).cosh()).abs() < 1e-12);
        }
        assert!((Bratu { upper: false }.theta() - 1.517_164_599).abs() < 1e-8);
    }
}
