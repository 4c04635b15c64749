//! Linear stability of the indented shell with bending: the neutral curve Δ_n(m; τ) of
//! the modes cos mθ, the true onset of wrinkling Δ_c(τ) = min_m Δ_n and the wrinkle number
//! m_c(τ) at threshold. (Ours, beyond the paper, which quotes only m ~ τ^{1/2}.)
//!
//! # The equations the modes perturb
//!
//! SI eqs. (fvk1:p>0), (fvk2:p>0) are the axisymmetric form of the dimensionless
//! shallow-shell (Donnell–Mushtari–Vlasov / Föppl–von Kármán) equations for the normal
//! displacement Z(ρ, θ) and the Airy function χ (Ψ = ∂χ/∂ρ in the axisymmetric case, so
//! σ_rr = Ψ/ρ, σ_θθ = Ψ'):
//!
//! ```text
//!   τ⁻²∇⁴Z + [χ, ρ²/2 − Z] = 1 − (F/2π) δ(ρ)/ρ,        ∇⁴χ = [ρ²/2, Z] − ½[Z, Z],
//! ```
//!
//! with the Monge–Ampère bracket `[a, b] = a_xx b_yy + a_yy b_xx − 2a_xy b_xy` and ρ²/2 the
//! spherical cap. Check: for axisymmetric a, b, `[a, b] = (1/ρ)(a'b')'`, so
//! `[χ, ρ²/2] = (1/ρ)(ρΨ)'`, `[χ, Z] = (1/ρ)(ΨZ')'` give (fvk1:p>0), and
//! `[ρ²/2, Z] − ½[Z, Z] = (1/ρ)(ρZ' − Z'²/2)'`, integrated once with `ρ⁻¹(ρΨ)' → ` finite at 0,
//! gives (fvk2:p>0).
//!
//! # The linear problem
//!
//! Put `Z = Z₀(ρ) + ε w(ρ) cos mθ`, `χ = χ₀(ρ) + ε f(ρ) cos mθ` about the axisymmetric
//! solution (Z₀, χ₀) of [`crate::bending`] (pressure included: it is the 1 and the ρ²/2).
//! For axisymmetric A and `b(ρ) cos mθ`, `[A, b cos mθ] = cos mθ {A''(b'/ρ − m²b/ρ²) + (A'/ρ) b''}`.
//! With `χ₀' = Ψ = ρP`, `χ₀'' = Q` (P = σ_rr, Q = σ_θθ) and `A = ρ²/2 − Z₀`
//! (`A'' = κ_r = 1 − Z₀''`, `A'/ρ = κ_θ = 1 − Z₀'/ρ`, the principal curvatures of the
//! indented cap), the O(ε) terms are
//!
//! ```text
//!   τ⁻²∇_m⁴w − [P w'' + Q(w'/ρ − m²w/ρ²)] + κ_θ f'' + κ_r(f'/ρ − m²f/ρ²) = 0,     (L1)
//!   ∇_m⁴f = κ_θ w'' + κ_r(w'/ρ − m²w/ρ²),                                         (L2)
//! ```
//!
//! `∇_m² = d²/dρ² + (1/ρ)d/dρ − m²/ρ²`. The point force does not enter (it is axisymmetric
//! and w(0) = 0 for m ≥ 2), nor does the pressure perturb (it is dead in the shallow-shell
//! equations). In s = ln ρ (D = d/ds), `ρ²∇_m² = D² − m²`, `ρ⁴∇_m⁴ = L₄ = ((D−2)²−m²)(D²−m²)`:
//!
//! ```text
//!   L₄w − τ²ρ² S[w] + τ²ρ² K[f] = 0,     L₄f = ρ² K[w],
//!   S = P(D² − D) + Q(D − m²),  K = κ_θ(D² − D) + κ_r(D − m²),
//!   L₄ = D⁴ − 4D³ + (4 − 2m²)D² + 4m²D + m²(m² − 4),
//! ```
//!
//! solved as 8 first-order equations in `y_k = D^k w/m^k`, `ŷ_k = D^k f̂/m^k`,
//! `f̂ = m²f` ([`mode`]). Locally (D ≪ m) they give `(m/ρ)⁴/τ² + Q(m/ρ)² + κ_r² = 0`: a mode
//! needs a hoop compression |Q| ≥ 2κ_r/τ at least, the classical shell balance.
//!
//! *Pole.* As ρ → 0 the coefficients τ²ρ²(…) vanish, L₄ has the roots
//! `−m, 2 − m, m, m + 2`, and a mode regular at the pole (w, f smooth, w(0) = 0) is in the
//! span of `ρ^m, ρ^{m+2}`: `(D − m)(D − m − 2)v = 0` and its D, for v = w and v = f,
//! imposed at the base state's core radius ρ₀ ≤ 10⁻⁸ (errors O(τ²ρ₀²)).
//!
//! *Far field* (ρ∞, where the base state is the membrane field P, Q = ½ ∓ a/ρ², κ = 1 up to
//! exponentially small terms). There (L2) reads `∇⁴f = ∇²w`, so `g = ∇²f − w` is harmonic,
//! `g = Aρ^{−m} + Bρ^m` **exactly**; (L1) becomes `τ⁻²∇⁴w − S[w] + w = −g`, whose solutions
//! are the four exponentials of `λ⁴ − τ²Tλ² + τ² = 0` (T = P(ρ∞); the base state's own
//! far field) and the algebraic `w = −g(1 + O(ρ⁻⁴))`; and f is then harmonic up to
//! `O(ρ^{−m−2})`, `f ≈ βρ^{−m} + γρ^m`. So a mode does **not** decay exponentially: it has
//! an algebraic tail `w ≈ −Aρ^{−m}`, `f ≈ βρ^{−m}` (σ ~ ρ^{−m−2}), slow for m = 2. The four
//! conditions exclude B, γ and the two growing exponentials:
//!
//! ```text
//!   (D + m) g = 0,   (D + m) f = 0,
//!   C₁[w] + C₁[g] = 0,  C₂[w] + C₂[g] = 0,   C₁ = 1 + (σ/τ) d/dρ + (1/τ) d²/dρ²,  C₂ = C₁ d/dρ,
//! ```
//!
//! σ = √(τ²T + 2τ) (C₁ annihilates the decaying exponentials, whose rates solve
//! λ² + σλ + τ = 0, and C₁[g] is evaluated with g ∝ ρ^{−m}, which removes the algebraic
//! part of w). The neglected terms are O(ρ∞⁻²) relative in the algebraic sector and
//! exponentially small in the exponential one; the error they put into Δ_n falls like
//! ρ∞^{−2m−2} or faster (an estimate: no convergence study in ρ∞ has been run yet).
//!
//! # The neutral curve
//!
//! For each m, Δ_n(m; τ) is the depth at which (L1), (L2) have a non-trivial solution.
//! [`mode::NeutralProblem`] solves the base state (5 equations, [`base`]) and the mode
//! (8 equations) together on one mesh, with both F and Δ unknown parameters and the
//! normalization `∫ w² d(ln ρ) = 1` (a 14th equation I' = w², I(s₀) = 0, I(s∞) = 1):
//! 16 boundary conditions for 14 + 2 unknowns. The first mode at a τ is seeded by the
//! dense method ([`chebyshev`]); others follow by continuation in m and τ. Δ_c(τ) is the
//! minimum over integer m ≥ 2; the continuous minimum (m real) by successive parabolic
//! interpolation.

pub mod base;
pub mod chebyshev;
pub mod mode;
pub mod search;

pub use search::{neutral_from, neutral_seeded, NeutralSolution};

use crate::TheoryError;
use base::BaseState;

/// The onset of wrinkling at one τ.
#[derive(Debug, Clone)]
pub struct StabilityOnset {
    pub tau: f64,
    /// Δ_c = min over integer m ≥ 2 of Δ_n(m; τ).
    pub delta_c: f64,
    /// The integer minimizer.
    pub m_c: u32,
    /// The minimizer over real m ≥ 2 and the minimum there.
    pub m_c_continuous: f64,
    pub delta_c_continuous: f64,
    /// Where the hoop stress of the axisymmetric state first vanishes (the older onset).
    pub hoop_onset: f64,
    /// Every neutral point (m, Δ_n) computed on the way, sorted by m.
    pub neutral: Vec<(f64, f64)>,
    /// Dense eigenvalue solves used.
    pub dense_solves: usize,
    /// The base state at Δ_c.
    pub base: BaseState,
}

/// Chebyshev points of the production dense solve (at τ = 52.5, m = 10, Δ_n moves by
/// 1.4e-5 from N = 120 to 160 and agrees with the boundary-value problem to 1e-10 at 160).
pub const DENSE_N: usize = 160;

fn check_tau(tau: f64) -> Result<(), TheoryError> {
    if !(tau.is_finite() && tau > 4.0 && tau <= 1e6) {
        return Err(TheoryError::OutOfRange {
            name: "tau",
            value: tau,
            range: "(4, 1e6]",
        });
    }
    Ok(())
}

fn check_m(m: f64) -> Result<(), TheoryError> {
    if !(m.is_finite() && (2.0..=1e5).contains(&m)) {
        return Err(TheoryError::OutOfRange {
            name: "m",
            value: m,
            range: "[2, 1e5]",
        });
    }
    Ok(())
}

/// Largest τ at which the base state is started from the bending module directly.
const TAU_DIRECT: f64 = 300.0;

/// The axisymmetric base state at (τ, Δ): from the bending module at τ ≤ 300, by
/// continuation in τ (factors of 3, reusing each refined mesh) above.
pub fn base_state(tau: f64, delta: f64) -> Result<BaseState, TheoryError> {
    check_tau(tau)?;
    let fail = |t: f64| {
        TheoryError::NotApplicable(format!(
            "no axisymmetric base state at tau = {t}, Delta = {delta}"
        ))
    };
    let t0 = tau.min(TAU_DIRECT);
    let mut b = base::from_bending(t0, delta, 1e-9).ok_or_else(|| fail(t0))?;
    let mut t = t0;
    while t < tau {
        t = (t * 3.0).min(tau);
        b = base::solve_from(&b, t, delta, 1e-9).ok_or_else(|| fail(t))?;
    }
    Ok(b)
}

/// The depth at which the hoop stress of the base state first vanishes (secant method on
/// the minimum nodal σ_θθ, refined by a parabola through its neighbours), from `b`.
pub fn hoop_onset(b: &BaseState) -> Result<(f64, BaseState), TheoryError> {
    let minq = |s: &BaseState| refined_min_hoop(s);
    let mut b0 = b.clone();
    let mut q0 = minq(&b0);
    let mut d1 = b.delta * 1.01;
    let mut b1 = base::solve_from(&b0, b.tau, d1, 1e-9)
        .ok_or_else(|| TheoryError::NotApplicable("no base state near the hoop onset".into()))?;
    let mut q1 = minq(&b1);
    for _ in 0..40 {
        let d2 = d1 - q1 * (d1 - b0.delta) / (q1 - q0);
        if (d2 - d1).abs() < 1e-11 * d1 {
            return Ok((d2, b1));
        }
        let b2 = base::solve_from(&b1, b.tau, d2, 1e-9)
            .ok_or_else(|| TheoryError::NotApplicable(format!("no base state at Delta = {d2}")))?;
        q0 = q1;
        b0 = b1;
        q1 = minq(&b2);
        d1 = d2;
        b1 = b2;
    }
    Err(TheoryError::NotApplicable(
        "the hoop-stress onset did not converge in 40 secant steps".into(),
    ))
}

fn refined_min_hoop(b: &BaseState) -> f64 {
    let n = 5;
    let x = &b.sol.x;
    let q: Vec<f64> = (0..x.len())
        .map(|i| base::stresses(b.force, x[i].exp(), &b.sol.y[i * n..(i + 1) * n]).1)
        .collect();
    let i = (1..x.len() - 1)
        .min_by(|&a, &c| q[a].total_cmp(&q[c]))
        .unwrap_or(1);
    // Sample the cubic finely between the neighbours.
    let (lo, hi) = (x[i - 1], x[i + 1]);
    (0..=200)
        .map(|k| {
            let s = lo + (hi - lo) * k as f64 / 200.0;
            base::stresses(b.force, s.exp(), &b.y(s)).1
        })
        .fold(f64::INFINITY, f64::min)
}

/// A first guess of the wrinkle number at threshold (only a starting point of the search).
fn m_guess(tau: f64) -> f64 {
    (0.7 * tau.powf(2.0 / 3.0)).max(2.0)
}

/// Neutral points known at one τ: (m, Δ_n, base state at Δ_n).
struct Known {
    pts: Vec<(f64, f64, BaseState)>,
    solves: usize,
}

impl Known {
    /// Δ_n at real m by the dense method, bracketed from 1 % below the nearest known point.
    fn at(&mut self, m: f64) -> Result<f64, TheoryError> {
        if let Some(p) = self.pts.iter().find(|p| (p.0 - m).abs() < 1e-12) {
            return Ok(p.1);
        }
        let near = self
            .pts
            .iter()
            .min_by(|a, b| (a.0 - m).abs().total_cmp(&(b.0 - m).abs()))
            .ok_or_else(|| TheoryError::NotApplicable("no base state to continue from".into()))?;
        let tau = near.2.tau;
        let start = base::solve_from(&near.2, tau, near.1 / 1.01, 1e-9).ok_or_else(|| {
            TheoryError::NotApplicable(format!(
                "no axisymmetric base state at tau = {tau}, Delta = {}",
                near.1 / 1.03
            ))
        })?;
        let (d, b, k) = chebyshev::dense_neutral(&start, m, DENSE_N, 1.01).ok_or_else(|| {
            TheoryError::NotApplicable(format!(
                "no neutral mode found for m = {m} at tau = {tau}: no sign change of the lowest eigenvalue \
                 between Delta = {:.6} and {:.6} ({} dense solves of {} Chebyshev points, base mesh {} nodes)",
                start.delta,
                3.0 * start.delta,
                self.solves,
                DENSE_N + 1,
                start.sol_nodes()
            ))
        })?;
        self.solves += k;
        self.pts.push((m, d, b));
        Ok(d)
    }
}

/// The minimum over real m ≥ 2: bracket from m0, then successive parabolic interpolation.
fn minimize(known: &mut Known, m0: f64) -> Result<(f64, f64), TheoryError> {
    let h = (0.2 * m0).max(1.0);
    let mut a = (m0 - h).max(2.0);
    let mut b = a + h;
    let mut c = b + h;
    let (mut fa, mut fb, mut fc) = (known.at(a)?, known.at(b)?, known.at(c)?);
    for _ in 0..40 {
        if fb <= fa && fb <= fc {
            break;
        }
        if fa < fb {
            if a <= 2.0 {
                return Ok((2.0, fa));
            }
            c = b;
            fc = fb;
            b = a;
            fb = fa;
            a = (b - (c - b) * 1.5).max(2.0);
            fa = known.at(a)?;
        } else {
            a = b;
            fa = fb;
            b = c;
            fb = fc;
            c = b + (b - a) * 1.5;
            fc = known.at(c)?;
        }
    }
    for _ in 0..30 {
        let num = (b - a).powi(2) * (fb - fc) - (b - c).powi(2) * (fb - fa);
        let den = (b - a) * (fb - fc) - (b - c) * (fb - fa);
        let mut x = if den.abs() > 0.0 {
            b - 0.5 * num / den
        } else {
            0.5 * (a + c)
        };
        if !(x > a && x < c && x.is_finite()) {
            x = 0.5 * (a + c);
        }
        if (x - b).abs() < 1e-3 * b || (c - a) < 2e-3 * b {
            return Ok((b, fb));
        }
        let fx = known.at(x)?;
        if fx < fb {
            if x < b {
                c = b;
                fc = fb;
            } else {
                a = b;
                fa = fb;
            }
            b = x;
            fb = fx;
        } else if x < b {
            a = x;
            fa = fx;
        } else {
            c = x;
            fc = fx;
        }
    }
    Ok((b, fb))
}

/// The onset of wrinkling at τ ∈ (4, 1e6]: Δ_c, m_c (integer and continuous), the
/// hoop-stress onset. Bad τ → [`TheoryError::OutOfRange`].
pub fn onset(tau: f64) -> Result<StabilityOnset, TheoryError> {
    onset_from(tau, None)
}

/// As [`onset`], continuing from the onset at a neighbouring τ when given.
pub fn onset_from(tau: f64, prev: Option<&StabilityOnset>) -> Result<StabilityOnset, TheoryError> {
    check_tau(tau)?;
    let fail = |d: f64| {
        TheoryError::NotApplicable(format!(
            "no axisymmetric base state at tau = {tau}, Delta = {d}"
        ))
    };
    let (b, m0) = match prev {
        Some(p) => {
            let m = (p.m_c_continuous * (tau / p.tau).powf(2.0 / 3.0)).max(2.0);
            let mut b = p.base.clone();
            // Continue in τ by factors of at most 3.
            let mut t = p.tau;
            while (t - tau).abs() > 1e-12 * tau {
                t = if tau > t {
                    (t * 3.0).min(tau)
                } else {
                    (t / 3.0).max(tau)
                };
                b = base::solve_from(&b, t, 2.45, 1e-9).ok_or_else(|| fail(2.45))?;
            }
            (b, m)
        }
        None => (base_state(tau, 2.45)?, m_guess(tau)),
    };
    let (hoop, bh) = hoop_onset(&b)?;
    let mut known = Known {
        pts: vec![],
        solves: 0,
    };
    // Seed: bracket upward from the hoop-stress onset.
    let (d0, b0, k) = chebyshev::dense_neutral(&bh, m0, DENSE_N, 1.03).ok_or_else(|| {
        TheoryError::NotApplicable(format!(
            "no neutral mode found for m = {m0:.3} at tau = {tau} between Delta = {hoop:.6} and {:.6} (Chebyshev N = {DENSE_N})",
            3.0 * hoop
        ))
    })?;
    known.solves += k;
    known.pts.push((m0, d0, b0));
    let (mc, dcc) = minimize(&mut known, m0)?;
    let lo = mc.floor().max(2.0);
    let hi = lo + 1.0;
    let dlo = known.at(lo)?;
    let dhi = known.at(hi)?;
    let (m_c, delta_c) = if dlo <= dhi { (lo, dlo) } else { (hi, dhi) };
    let base = known
        .pts
        .iter()
        .find(|p| p.0 == m_c)
        .map(|p| p.2.clone())
        .ok_or_else(|| fail(delta_c))?;
    let mut neutral: Vec<(f64, f64)> = known.pts.iter().map(|p| (p.0, p.1)).collect();
    neutral.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(StabilityOnset {
        tau,
        delta_c,
        m_c: m_c as u32,
        m_c_continuous: mc,
        delta_c_continuous: dcc,
        hoop_onset: hoop,
        neutral,
        dense_solves: known.solves,
        base,
    })
}

/// The neutral curve Δ_n(m; τ) at the integers `ms` (each ≥ 2), by continuation from the
/// onset. Returns (m, Δ_n) pairs.
pub fn neutral_curve(on: &StabilityOnset, ms: &[u32]) -> Result<Vec<(u32, f64)>, TheoryError> {
    let mut known = Known {
        pts: vec![(on.m_c as f64, on.delta_c, on.base.clone())],
        solves: 0,
    };
    let mut out = Vec::with_capacity(ms.len());
    for &m in ms {
        check_m(m as f64)?;
        out.push((m, known.at(m as f64)?));
    }
    Ok(out)
}

/// The neutral mode at (τ, m) by the boundary-value problem (the base state and the mode
/// solved together, F and Δ unknown), seeded by the dense method at `b` (a base state at a
/// depth near Δ_n) with its depth multiplied by `perturb` (1.02 in the test: the solver must
/// find Δ_n itself).
pub fn neutral_bvp(b: &BaseState, m: f64, perturb: f64) -> Result<NeutralSolution, TheoryError> {
    check_m(m)?;
    search::neutral_seeded(b, m, perturb)
}

impl StabilityOnset {
    /// This onset in the form the force curve takes ([`crate::curve::CurveSolver::with_onset`]):
    /// Δ_c, the axisymmetric F there, ρ_c = the radius of minimum hoop stress at Δ_c, and the
    /// criterion with m_c.
    pub fn wrinkling_onset(&self) -> crate::curve::WrinklingOnset {
        crate::curve::WrinklingOnset {
            delta_c: self.delta_c,
            force_c: self.base.force,
            rho_c: self.base.min_hoop().1,
            criterion: crate::curve::OnsetCriterion::LinearStability { m: self.m_c },
        }
    }
}
