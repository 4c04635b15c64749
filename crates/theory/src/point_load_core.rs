//! The membrane equations near a point force, in variables that are smooth and free of
//! cancellation at the indenter.
//!
//! With `t = ρ^{2/3}`, `Φ = ρΨ = t² W` and `U = t dΦ/dη` (`η = ρ²`), the membrane equations
//! (see [`crate::membrane`], eq. 3 there) are
//!
//! ```text
//!   Z_t = 3t²/2 + 3g/(4W),   W_t = (3U − 2W)/t,   U_t = (U − N)/t + 3t³/8,
//!   g = F/π − t³,   N = 3g²/(32W²).
//! ```
//!
//! A regular solution has `W(0) = a`, `U(0) = 2a/3` with `a³ = 9F²/(64π²)` (Föppl's point
//! loaded membrane): `W − a`, `3U − 2W` and `U − N` vanish like `t²`. Evaluated from `W` and
//! `U` these differences of O(1) numbers lose their digits near the indenter, and, divided
//! by `t`, their rounding error grows without bound as the mesh is refined there; and the
//! linearization about the core has the exponents `t²` (a free mode) and `t⁻³`, so regular
//! solutions are not fixed by their value at `t = 0`. Both problems go away with the
//! unknowns `y = (Z, ω, σ)`:
//!
//! ```text
//!   W = χa + t²ω,   U = χN + t²(σ + 8ω)/3,   χ(t) = 1/(1 + t⁶)
//! ```
//!
//! (`χ` switches the subtraction off far away, where `N` grows like `t⁴`). The free mode is
//! the value `ω(0)` and `σ = 3ε − 8ω` (`ε = (U − χN)/t²`) is the combination that must vanish
//! at the indenter. Substituting, with `1 − χ = t⁶χ` and `9F²/(32π²) = 2a³`, and collecting
//! the terms so that nothing cancels (every bracket below is computed from small quantities
//! and its `t`-powers are divided out exactly):
//!
//! ```text
//!   P = [ω(6χatω + 4t³ω² − 2a²χ²t⁵) + 2a²χ²t³(W + a) + χ(9t³/32 − 9F/(16π))]/W²,
//!   Q̂ = σ + 2ω + tP                       (3U − 2W = t² Q̂),
//!   K = t(2tP − 12ω)/(3W)                  (χ·2N/W − 4/3 = tK),
//!   R = t³χN(6χ − 1) + 3t/8 + 9χg/(16W²),
//!
//!   Z_t = 3t²/2 + 3g/(4W),
//!   ω_t = σ/t + P + 6t³χ²a,
//!   σ_t = −5σ/t − 4P + 3KQ̂ + 3R − 48t³χ²a.
//! ```
//!
//! This is `y' = S y/t + f(t, y)` with `S = [[0,0,0],[0,0,1],[0,0,−5]]` (eigenvalues 0, 0, −5)
//! and `f` regular at `t = 0`, the form that the collocation solver's singular term handles
//! (as scipy's `solve_bvp` does): the necessary condition `S y(0) = 0` is `σ(0) = 0`.
//! A test checks these equations against the physical form by the chain rule.

use std::f64::consts::PI;

/// `a(F) = (9F²/(64π²))^{1/3}`, the core coefficient `Ψ ≈ a ρ^{1/3}`.
///
/// The right-hand side is evaluated at thousands of nodes for the same F, so the last value
/// is remembered (per thread).
pub fn core_coefficient(force: f64) -> f64 {
    thread_local! {
        static LAST: std::cell::Cell<(f64, f64)> = const { std::cell::Cell::new((f64::NAN, f64::NAN)) };
    }
    LAST.with(|c| {
        let (f, a) = c.get();
        if f == force {
            a
        } else {
            let a = (9.0 * force * force / (64.0 * PI * PI)).cbrt();
            c.set((force, a));
            a
        }
    })
}

/// The singular term `S` of the core equations (row-major 3 × 3).
pub const SINGULAR_TERM: [f64; 9] = [0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -5.0];

/// The intermediate quantities of the core at `t`.
struct Parts {
    a: f64,
    chi: f64,
    w: f64,
    g: f64,
    n: f64,
    p: f64,
    q_hat: f64,
}

fn parts(t: f64, y: &[f64], force: f64) -> Parts {
    let a = core_coefficient(force);
    let t3 = t * t * t;
    let chi = 1.0 / (1.0 + t3 * t3);
    let (omega, sigma) = (y[1], y[2]);
    let w = chi * a + t * t * omega;
    let g = force / PI - t3;
    let n = 3.0 * g * g / (32.0 * w * w);
    let p = (omega
        * (6.0 * chi * a * t * omega + 4.0 * t3 * omega * omega
            - 2.0 * a * a * chi * chi * t3 * t * t)
        + 2.0 * a * a * chi * chi * t3 * (w + a)
        + chi * (9.0 * t3 / 32.0 - 9.0 * force / (16.0 * PI)))
        / (w * w);
    let q_hat = sigma + 2.0 * omega + t * p;
    Parts {
        a,
        chi,
        w,
        g,
        n,
        p,
        q_hat,
    }
}

/// The physical `(Z, W, U)` from the unknowns `(Z, ω, σ)` at `t`.
pub fn physical(t: f64, y: &[f64], force: f64) -> [f64; 3] {
    let pt = parts(t, y, force);
    [
        y[0],
        pt.w,
        pt.chi * pt.n + t * t * (y[2] + 8.0 * y[1]) / 3.0,
    ]
}

/// The unknowns `(Z, ω, σ)` from the physical `(Z, W, U)` at `t > 0`.
pub fn unknowns(t: f64, z: f64, w: f64, u: f64, force: f64) -> [f64; 3] {
    let chi = 1.0 / (1.0 + t.powi(6));
    let g = force / PI - t * t * t;
    let n = 3.0 * g * g / (32.0 * w * w);
    let omega = (w - chi * core_coefficient(force)) / (t * t);
    let eps = (u - chi * n) / (t * t);
    [z, omega, 3.0 * eps - 8.0 * omega]
}

/// `2U − W = t σ_θθ`, computed as `(2t²Q̂ + W)/3`.
pub fn hoop_times_t(t: f64, y: &[f64], force: f64) -> f64 {
    let pt = parts(t, y, force);
    (2.0 * t * t * pt.q_hat + pt.w) / 3.0
}

/// The regular part `f(t, y)` of the core equations (the singular term is
/// [`SINGULAR_TERM`]` y/t`), valid at `t = 0` too.
pub fn rhs(t: f64, y: &[f64], force: f64, f: &mut [f64]) {
    let pt = parts(t, y, force);
    let t3 = t * t * t;
    let k = t * (2.0 * t * pt.p - 12.0 * y[1]) / (3.0 * pt.w);
    let r = t3 * pt.chi * pt.n * (6.0 * pt.chi - 1.0)
        + 0.375 * t
        + 9.0 * pt.chi * pt.g / (16.0 * pt.w * pt.w);
    let c6 = 6.0 * t3 * pt.chi * pt.chi * pt.a;
    f[0] = 1.5 * t * t + 0.75 * pt.g / pt.w;
    f[1] = pt.p + c6;
    f[2] = -4.0 * pt.p + 3.0 * k * pt.q_hat + 3.0 * r - 8.0 * c6;
}

/// The Jacobians of [`rhs`], `∂f/∂y` (3 × 3) and `∂f/∂F`, by central differences (the
/// expressions are smooth; steps relative to the variables' scales).
pub fn jacobian(t: f64, y: &[f64], force: f64, dy: &mut [f64], df: &mut [f64]) {
    let mut fp = [0.0; 3];
    let mut fm = [0.0; 3];
    for c in 0..3 {
        let h = 1e-6 * (1.0 + y[c].abs());
        let (mut yp, mut ym) = ([y[0], y[1], y[2]], [y[0], y[1], y[2]]);
        yp[c] += h;
        ym[c] -= h;
        rhs(t, &yp, force, &mut fp);
        rhs(t, &ym, force, &mut fm);
        for r in 0..3 {
            dy[r * 3 + c] = (fp[r] - fm[r]) / (2.0 * h);
        }
    }
    let h = 1e-6 * (1.0 + force.abs());
    rhs(t, y, force + h, &mut fp);
    rhs(t, y, force - h, &mut fm);
    for r in 0..3 {
        df[r] = (fp[r] - fm[r]) / (2.0 * h);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The equations in `(Z, ω, σ)` are the membrane equations in `(Z, W, U)`:
    /// `Z_t = 3t²/2 + 3g/(4W)`, `W_t = (3U − 2W)/t`, `U_t = (U − N)/t + 3t³/8`, checked by
    /// differentiating the change of variables along a path with central differences.
    #[test]
    fn agrees_with_the_physical_form() {
        let force = 3.7;
        let path = |t: f64| [-1.1 + 0.3 * t, 0.4 - 0.2 * t * t, 0.9 + 0.5 * t];
        for &t in &[0.05, 0.4, 1.3] {
            let y = path(t);
            let [_, w, u] = physical(t, &y, force);
            let g = force / PI - t.powi(3);
            let n = 3.0 * g * g / (32.0 * w * w);
            // Total derivatives of W and U along the path from the core equations.
            let mut f = [0.0; 3];
            rhs(t, &y, force, &mut f);
            let dy = [f[0], f[1] + y[2] / t, f[2] - 5.0 * y[2] / t];
            let h = 1e-6;
            let along = |dt: f64| {
                let yy = [y[0] + dt * dy[0], y[1] + dt * dy[1], y[2] + dt * dy[2]];
                physical(t + dt, &yy, force)
            };
            let (pp, mm) = (along(h), along(-h));
            let wt = (pp[1] - mm[1]) / (2.0 * h);
            let ut = (pp[2] - mm[2]) / (2.0 * h);
            assert!((f[0] - (1.5 * t * t + 0.75 * g / w)).abs() < 1e-12);
            let want_wt = (3.0 * u - 2.0 * w) / t;
            let want_ut = (u - n) / t + 0.375 * t.powi(3);
            assert!(
                (wt - want_wt).abs() < 1e-6 * (1.0 + want_wt.abs()),
                "t={t}: W_t {wt} vs {want_wt}"
            );
            assert!(
                (ut - want_ut).abs() < 1e-6 * (1.0 + want_ut.abs()),
                "t={t}: U_t {ut} vs {want_ut}"
            );
            assert!((hoop_times_t(t, &y, force) - (2.0 * u - w)).abs() < 1e-12);
            let back = unknowns(t, y[0], w, u, force);
            for c in 0..3 {
                assert!((back[c] - y[c]).abs() < 1e-9);
            }
        }
    }

    /// At the indenter the regular part is finite, and on the core (`ω = σ = 0`) gives
    /// `Z_t(0) = 3F/(4πa)`.
    #[test]
    fn regular_part_is_finite_at_the_indenter() {
        let force = 2.0;
        let mut f = [0.0; 3];
        rhs(0.0, &[-1.0, 0.3, 0.0], force, &mut f);
        assert!(f.iter().all(|v| v.is_finite()));
        rhs(0.0, &[-1.0, 0.0, 0.0], force, &mut f);
        let a = core_coefficient(force);
        assert!((f[0] - 3.0 * force / (4.0 * PI * a)).abs() < 1e-14);
    }
}
