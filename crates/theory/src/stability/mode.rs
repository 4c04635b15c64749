//! The coupled boundary-value problem for a neutral mode: the base state (5 components,
//! [`super::base`]) and the mode (w, f) of wavenumber m (8 components, derivatives in
//! s = ln ρ scaled by m), plus a normalization integral, on one mesh in s, with F and Δ the
//! unknown parameters (see the module documentation of [`super`] for the equations).
//!
//! Components (node-major in the solver): `0..5` the base `(Z, θ, M, p̃, d̃)`;
//! `5..9` `y_k = D^k w / m^k`; `9..13` `ŷ_k = D^k f̂ / m^k`, `f̂ = m² f`; `13` the
//! normalization integral `I(s) = ∫ w² ds`. Parameters `(F, Δ)`.

use super::base::{self, IM, ITH};
use shellindent_bvp::{BvpProblem, Solution};

pub(crate) const NB: usize = 5;
pub(crate) const IW: usize = 5;
pub(crate) const IF: usize = 9;
pub(crate) const II: usize = 13;
pub(crate) const N: usize = 14;

/// The coefficients of the mode equations at one radius: σ_rr = P, σ_θθ = Q and the
/// curvatures of the deformed base shape, κ_θ = 1 − Z'/ρ, κ_r = 1 − Z''.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Coefficients {
    pub p: f64,
    pub q: f64,
    pub kt: f64,
    pub kr: f64,
}

/// The coefficients from the base variables `(Z, θ, M, p̃, d̃)` at s, force F.
/// (Z'' = θ' = M − θ/ρ, since M = ∇²Z = θ' + θ/ρ.)
pub(crate) fn coefficients(force: f64, s: f64, y: &[f64]) -> Coefficients {
    let r = s.exp();
    let (p, q) = base::stresses(force, r, y);
    let tr = y[ITH] / r;
    Coefficients {
        p,
        q,
        kt: 1.0 - tr,
        kr: 1.0 - y[IM] + tr,
    }
}

/// The mode right-hand side (8 components) at s for wavenumber m (real, ≥ 2).
pub(crate) fn mode_rhs(tau: f64, m: f64, s: f64, c: &Coefficients, y: &[f64], out: &mut [f64]) {
    let r2 = (2.0 * s).exp();
    let (w, f) = (&y[0..4], &y[4..8]);
    let lin = |v: &[f64]| {
        4.0 * v[3] - (4.0 - 2.0 * m * m) / m * v[2] - 4.0 * v[1] - (m * m - 4.0) / m * v[0]
    };
    // Scaled operators: S_w w / m², K f / m⁰ (f = f̂/m²), K w / m².
    let sw = c.p * (w[2] - w[1] / m) + c.q * (w[1] / m - w[0]);
    let kf = c.kt * (f[2] - f[1] / m) + c.kr * (f[1] / m - f[0]);
    let kw = c.kt * (w[2] - w[1] / m) + c.kr * (w[1] / m - w[0]);
    let t2r2 = tau * tau * r2;
    out[0] = m * w[1];
    out[1] = m * w[2];
    out[2] = m * w[3];
    out[3] = lin(w) + t2r2 / m * sw - t2r2 / (m * m * m) * kf;
    out[4] = m * f[1];
    out[5] = m * f[2];
    out[6] = m * f[3];
    out[7] = lin(f) + r2 * m * kw;
}

/// The matrix `M` (row-major 8×8) of the linear map [`mode_rhs`], `out = M y`, written out
/// entry by entry with the floating-point operations that [`mode_rhs`] applies to a unit
/// vector (so it equals the matrix found by probing [`mode_rhs`] with the 8 unit vectors,
/// which a test checks, at an eighth of the cost).
pub(crate) fn mode_matrix(tau: f64, m: f64, s: f64, c: &Coefficients, out: &mut [f64; 64]) {
    let r2 = (2.0 * s).exp();
    let t2r2 = tau * tau * r2;
    // lin(e_k): 4v₃ − (4 − 2m²)/m v₂ − 4v₁ − (m² − 4)/m v₀.
    let lin = [-((m * m - 4.0) / m), -4.0, -((4.0 - 2.0 * m * m) / m), 4.0];
    // S_w e_k, K e_k (the same form with P, Q or κ_θ, κ_r): a(v₂ − v₁/m) + b(v₁/m − v₀).
    let op = |a: f64, b: f64| [-b, a * -(1.0 / m) + b * (1.0 / m), a, 0.0];
    let sw = op(c.p, c.q);
    let k = op(c.kt, c.kr);
    let (a3, b3, a7) = (t2r2 / m, t2r2 / (m * m * m), r2 * m);
    out.iter_mut().for_each(|v| *v = 0.0);
    for j in 0..3 {
        out[j * 8 + j + 1] = m;
        out[(4 + j) * 8 + 4 + j + 1] = m;
    }
    for j in 0..4 {
        out[3 * 8 + j] = lin[j] + a3 * sw[j];
        out[3 * 8 + 4 + j] = -(b3 * k[j]);
        out[7 * 8 + j] = a7 * k[j];
        out[7 * 8 + 4 + j] = lin[j];
    }
}

/// The four regularity conditions at the pole for one field (scaled derivatives v):
/// the field lies in the span of ρ^m, ρ^{m+2}, i.e. (D − m)(D − m − 2)v = 0 and its D.
pub(crate) fn pole_conditions(m: f64, v: &[f64]) -> [f64; 2] {
    let (b1, b0) = (2.0 + 2.0 / m, 1.0 + 2.0 / m);
    [v[2] - b1 * v[1] + b0 * v[0], v[3] - b1 * v[2] + b0 * v[1]]
}

/// The four far-field conditions at ρ = b (see the module documentation of [`super`]):
/// `g = ∇²f − w ∝ ρ^{−m}`, the harmonic part of f ∝ ρ^{−m}, and no growing exponential
/// in w once the algebraic part −g is taken out (T = σ_rr(b)).
pub(crate) fn far_conditions(tau: f64, m: f64, b: f64, t: f64, w: &[f64], f: &[f64]) -> [f64; 4] {
    let b2 = b * b;
    let sigma = (tau * tau * t + 2.0 * tau).max(0.0).sqrt();
    let g = (f[2] - f[0]) / b2 - w[0];
    let ca = (f[3] - f[1] + (1.0 - 2.0 / m) * (f[2] - f[0])) / b2 - w[1] - w[0];
    let cb = f[1] + f[0];
    let wr = m * w[1] / b;
    let wrr = (m * m * w[2] - m * w[1]) / b2;
    let wrrr = (m * m * m * w[3] - 3.0 * m * m * w[2] + 2.0 * m * w[1]) / (b2 * b);
    let g1 = 1.0 - sigma * m / (tau * b) + m * (m + 1.0) / (tau * b2);
    let g2 =
        -m / b + sigma * m * (m + 1.0) / (tau * b2) - m * (m + 1.0) * (m + 2.0) / (tau * b2 * b);
    let c1 = w[0] + sigma / tau * wr + wrr / tau + g1 * g;
    let c2 = (wr + sigma / tau * wrr + wrrr / tau + g2 * g) / (1.0 + m / b);
    [ca, cb, c1, c2]
}

/// The coupled problem.
pub(crate) struct NeutralProblem {
    pub tau: f64,
    pub m: f64,
    pub s0: f64,
    pub rho_inf: f64,
}

impl BvpProblem for NeutralProblem {
    fn dimension(&self) -> usize {
        N
    }
    fn parameters(&self) -> usize {
        2
    }
    fn rhs(&self, s: f64, y: &[f64], p: &[f64], f: &mut [f64]) {
        let shell = base::base_problem(self.tau, p[1], self.s0, self.rho_inf, 1.0);
        shell.rhs(s, &y[..NB], &p[..1], &mut f[..NB]);
        let c = coefficients(p[0], s, &y[..NB]);
        mode_rhs(self.tau, self.m, s, &c, &y[IW..II], &mut f[IW..II]);
        f[II] = y[IW] * y[IW];
    }
    fn bc(&self, ya: &[f64], yb: &[f64], p: &[f64], g: &mut [f64]) {
        let shell = base::base_problem(self.tau, p[1], self.s0, self.rho_inf, 1.0);
        shell.bc(&ya[..NB], &yb[..NB], &p[..1], &mut g[..6]);
        let pw = pole_conditions(self.m, &ya[IW..IF]);
        let pf = pole_conditions(self.m, &ya[IF..II]);
        g[6] = pw[0];
        g[7] = pw[1];
        g[8] = pf[0];
        g[9] = pf[1];
        let (t, _) = base::stresses(p[0], self.rho_inf, &yb[..NB]);
        let far = far_conditions(self.tau, self.m, self.rho_inf, t, &yb[IW..IF], &yb[IF..II]);
        g[10..14].copy_from_slice(&far);
        g[14] = ya[II];
        g[15] = yb[II] - 1.0;
    }
}

/// The residual of the neutral mode in the linear equations written in ρ (not in s, and
/// not the scaled first-order form that was solved), at the midpoints of the solver's
/// mesh, each relative to the largest of its terms:
///
/// ```text
///   τ⁻²∇⁴w − σ_rr w'' − σ_θθ(w'/ρ − m²w/ρ²) + κ_θ f'' + κ_r(f'/ρ − m²f/ρ²) = 0,
///   ∇⁴f − κ_θ w'' − κ_r(w'/ρ − m²w/ρ²) = 0,
/// ```
///
/// with `∇⁴v = v'''' + 2v'''/ρ − (1+2m²)v''/ρ² + (1+2m²)v'/ρ³ + (m⁴−4m²)v/ρ⁴` and the
/// fourth derivatives from the derivative of the solver's C¹ cubic. Only points where w is
/// above 1e-6 of its maximum count. Returns the largest of the two relative residuals.
pub(crate) fn residual_in_rho(sol: &Solution, tau: f64, m: f64, force: f64) -> f64 {
    let n = N;
    let wmax = sol
        .y
        .iter()
        .skip(IW)
        .step_by(n)
        .fold(0.0f64, |a, &v| a.max(v.abs()));
    let mut worst = 0.0f64;
    for k in 0..sol.x.len() - 1 {
        let s = 0.5 * (sol.x[k] + sol.x[k + 1]);
        let y = sol.interpolant.eval(s);
        let dy = sol.interpolant.derivative(s);
        if y[IW].abs() < 1e-6 * wmax {
            continue;
        }
        let r = s.exp();
        let c = coefficients(force, s, &y[..NB]);
        // ρ-derivatives from the s-derivatives D^k v = m^k v_k (and D⁴ v = m³ v_3').
        let rho_derivs = |v: &[f64], d3: f64, scale: f64| {
            let d = [
                v[0],
                m * v[1],
                m * m * v[2],
                m * m * m * v[3],
                m * m * m * d3,
            ];
            let d: Vec<f64> = d.iter().map(|x| x / scale).collect();
            [
                d[0],
                d[1] / r,
                (d[2] - d[1]) / (r * r),
                (d[3] - 3.0 * d[2] + 2.0 * d[1]) / (r * r * r),
                (d[4] - 6.0 * d[3] + 11.0 * d[2] - 6.0 * d[1]) / (r * r * r * r),
            ]
        };
        let w = rho_derivs(&y[IW..IF], dy[IW + 3], 1.0);
        let f = rho_derivs(&y[IF..II], dy[IF + 3], m * m);
        let bih = |v: &[f64; 5]| {
            let k = 1.0 + 2.0 * m * m;
            [
                v[4],
                2.0 * v[3] / r,
                -k * v[2] / (r * r),
                k * v[1] / (r * r * r),
                (m.powi(4) - 4.0 * m * m) * v[0] / r.powi(4),
            ]
        };
        let hoop = |v: &[f64; 5]| v[1] / r - m * m * v[0] / (r * r);
        let bw = bih(&w);
        let bf = bih(&f);
        let t1: Vec<f64> = bw
            .iter()
            .map(|v| v / (tau * tau))
            .chain([-c.p * w[2], -c.q * hoop(&w), c.kt * f[2], c.kr * hoop(&f)])
            .collect();
        let t2: Vec<f64> = bf
            .iter()
            .copied()
            .chain([-c.kt * w[2], -c.kr * hoop(&w)])
            .collect();
        for t in [t1, t2] {
            let sum: f64 = t.iter().sum();
            let big = t.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            if big > 0.0 {
                worst = worst.max(sum.abs() / big);
            }
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The written-out matrix equals the matrix of `mode_rhs` found by probing it with the
    /// unit vectors, entry by entry and exactly, at several radii, wavenumbers and sets of
    /// coefficients of both signs.
    #[test]
    fn mode_matrix_is_the_matrix_of_mode_rhs() {
        let cases = [
            (52.5, 10.0, -0.3, [0.41, -0.02, 0.93, 1.7]),
            (26.2, 2.0, 0.7, [0.05, 0.3, -0.2, 0.6]),
            (1e4, 208.6, 0.1, [1.3, -1e-3, 0.5, -2.1]),
        ];
        for (tau, m, s, [p, q, kt, kr]) in cases {
            let c = Coefficients { p, q, kt, kr };
            let mut direct = [0.0; 64];
            mode_matrix(tau, m, s, &c, &mut direct);
            let mut e = [0.0; 8];
            let mut col = [0.0; 8];
            for j in 0..8 {
                e[j] = 1.0;
                mode_rhs(tau, m, s, &c, &e, &mut col);
                e[j] = 0.0;
                for i in 0..8 {
                    assert_eq!(
                        direct[i * 8 + j],
                        col[i],
                        "entry ({i}, {j}) at tau {tau}, m {m}"
                    );
                }
            }
        }
    }
}
