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
//! ρ∞^{−2m−2} (an estimate; measured for m = 2 at τ = 52.5, Δ_n ≈ 14.84: cutting the mode
//! at R = 5.66, 8, 11.3, 16 moves Δ_n by 7.3e-2, 9.7e-3, 1.0e-3 against R = 16, order 5.8,
//! test `far_field_truncation_converges_m_2`; at the default ρ∞ ≈ 20 this extrapolates to
//! ~2e-6 relative for m = 2, and it is far smaller for the m ≳ 5 of the onset).
//!
//! # The neutral curve
//!
//! For each m, Δ_n(m; τ) is the depth at which (L1), (L2) have a non-trivial solution.
//! Three discretizations compute it:
//!
//! - **Production** ([`banded`], driven by [`continuation`]): Simpson collocation of the
//!   8 mode equations on a graded mesh resolving every rate of the equations, an
//!   almost-block-diagonal matrix factorized in O(N) by `shellindent-bvp`'s elimination, and
//!   the eigenvalue of the discrete pencil nearest the branch's prediction by inverse
//!   iteration; its zero in Δ by the secant method over base states of one τ solved on one
//!   mesh. Δ_c,cont is the zero of min_m λ (m real, successive parabolic interpolation),
//!   Δ_c the smaller of Δ_n at the two integers around m_c,cont; each τ of a range starts
//!   from the previous one (meshes, and power-law predictors of Δ_c, m_c, the hoop onset).
//! - **Check 1** ([`chebyshev`]): Chebyshev collocation on a window, dense QZ.
//! - **Check 2** ([`mode::NeutralProblem`]): the base state (5 equations, [`base`]) and the
//!   mode (8 equations) solved together by `shellindent-bvp` on one adaptive mesh, with F
//!   and Δ unknown parameters and the normalization `∫ w² d(ln ρ) = 1` (a 14th equation
//!   I' = w², I(s₀) = 0, I(s∞) = 1): 16 boundary conditions for 14 + 2 unknowns, seeded by
//!   the dense method.
//!
//! Measured (tests): banded and BVP agree to 3e-9 relative at τ = 52.5, m = 10; the dense
//! method (N = 160) differs from the banded by 4.7e-7 (τ = 30, m = 6), 5.4e-7 (52.5, 10) and
//! 4.7e-6 (100, 14), its resolution error growing with τ. Why the dense method
//! fails at τ ≳ 10³: inside its window the equations have the fast tension rates
//! D ≈ τρ√σ_rr (10× m at τ = 10³, 10²× at 10⁵) that its 161 points do not resolve (see
//! [`banded`]); the banded mesh is graded by them.

pub mod banded;
pub mod base;
pub mod chebyshev;
pub mod continuation;
mod fixed_mesh;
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
    /// Banded eigenvalue solves used ([`banded`]).
    pub eigen_solves: usize,
    /// Base-state solves on the shared meshes (the adaptive ones not counted).
    pub base_solves: usize,
    /// The base state at Δ_c.
    pub base: BaseState,
    /// The base state at the hoop-stress onset.
    pub hoop_base: BaseState,
    trend: Trend,
    /// dΛ/dΔ at Δ_c,cont, Λ = min over real m of the eigenvalue of [`banded`] (the
    /// continuation's prediction of the slope at the next τ).
    lambda_slope: f64,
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
        t = (t * 1.5).min(tau);
        b = continue_in_tau(&b, t, delta).ok_or_else(|| fail(t))?;
    }
    Ok(b)
}

/// The depth at which the hoop stress of the base state first vanishes: the secant method
/// on the least σ_θθ (nodal minimum refined on the interpolant), the states solved on the
/// mesh of `b` refined at `b`'s depth.
pub fn hoop_onset(b: &BaseState) -> Result<(f64, BaseState), TheoryError> {
    let (d, s, _) = continuation::hoop_onset_chain(b.clone())?;
    Ok((d, s))
}

/// The membrane-limit onset Δ* (the hoop-stress onset as τ → ∞, `axisym --onset` of the
/// membrane model), used only by the predictors of the continuation in τ.
pub(crate) const DELTA_MEMBRANE: f64 = 2.5196073;

/// Predictors at τ from nothing (rough power-law fits of earlier results, only a starting
/// point): up to τ = 10³, Δ_c − Δ* ≈ 2.28 (τ/26.2)^{−0.78}, m_c ≈ 7.2 (τ/26.2)^{0.5},
/// Δ* − Δ_hoop ≈ 0.073 (τ/26.2)^{−0.95}; above, the local laws between τ = 10³ and 10⁴
/// (Δ_c − Δ* ≈ 0.145 (τ/10³)^{−0.67}, m_c ≈ 47.3 (τ/10³)^{0.65}, Δ* − Δ_hoop ≈
/// 0.00211 (τ/10³)^{−1}); the m search of the first state starts ±8 % around the prediction,
/// so a prediction off by a factor 1.5 (the first law's at 10⁴) costs many steps.
fn cold_prediction(tau: f64) -> (f64, f64, f64) {
    if tau > 1e3 {
        let r = tau / 1e3;
        return (
            DELTA_MEMBRANE + 0.145 * r.powf(-0.67),
            47.3 * r.powf(0.65),
            DELTA_MEMBRANE - 0.00211 / r,
        );
    }
    let r = tau / 26.2;
    (
        DELTA_MEMBRANE + 2.28 * r.powf(-0.78),
        (7.2 * r.sqrt()).max(2.5),
        DELTA_MEMBRANE - 0.073 * r.powf(-0.95),
    )
}

/// Local power laws of the excess Δ_c − Δ*, of m_c and of the hoop deficit in τ (used to
/// predict the next τ of a continuation).
#[derive(Debug, Clone, Copy)]
struct Trend {
    excess: f64,
    m: f64,
    hoop: f64,
}

const COLD_TREND: Trend = Trend {
    excess: -0.78,
    m: 0.5,
    hoop: -0.95,
};

/// The state at (τ, Δ) from `b` (another τ and Δ): directly, or through intermediate
/// values (geometric means of τ and the mean of Δ, halving up to 5 times) where the
/// solver fails.
fn continue_in_tau(b: &BaseState, tau: f64, delta: f64) -> Option<BaseState> {
    fn go(b: &BaseState, tau: f64, delta: f64, depth: u32) -> Option<BaseState> {
        if let Some(s) = base::solve_from(b, tau, delta, continuation::BASE_TOL) {
            return Some(s);
        }
        if depth == 0 {
            return None;
        }
        let mid = go(b, (b.tau * tau).sqrt(), 0.5 * (b.delta + delta), depth - 1)?;
        go(&mid, tau, delta, depth - 1)
    }
    go(b, tau, delta, 5)
}

/// The onset of wrinkling at τ ∈ (4, 1e6]: Δ_c, m_c (integer and continuous), the
/// hoop-stress onset. Bad τ → [`TheoryError::OutOfRange`].
pub fn onset(tau: f64) -> Result<StabilityOnset, TheoryError> {
    onset_from(tau, None)
}

/// As [`onset`], continuing from the onset at a neighbouring τ when given (its states are
/// the starting meshes, its Δ_c, m_c and hoop onset, with the local power laws between it and
/// its own predecessor, the predictors).
pub fn onset_from(tau: f64, prev: Option<&StabilityOnset>) -> Result<StabilityOnset, TheoryError> {
    check_tau(tau)?;
    let fail = |d: f64, t: f64| {
        TheoryError::NotApplicable(format!(
            "no axisymmetric base state at tau = {t}, Delta = {d}"
        ))
    };
    let predict = |p: &StabilityOnset, t: f64| {
        let r = t / p.tau;
        (
            DELTA_MEMBRANE + (p.delta_c_continuous - DELTA_MEMBRANE) * r.powf(p.trend.excess),
            (p.m_c_continuous * r.powf(p.trend.m)).max(2.0),
            DELTA_MEMBRANE - (DELTA_MEMBRANE - p.hoop_onset) * r.powf(p.trend.hoop),
        )
    };
    let (d_pred, m_pred, h_pred, reference, hoop_start) = match prev {
        Some(p) => {
            // Continue in τ by factors of at most 1.5, each at its predicted depths.
            let (mut b, mut bh) = (p.base.clone(), p.hoop_base.clone());
            let mut t = p.tau;
            while (t - tau).abs() > 1e-12 * tau {
                t = if tau > t {
                    (t * 1.5).min(tau)
                } else {
                    (t / 1.5).max(tau)
                };
                let (d, _, h) = predict(p, t);
                b = continue_in_tau(&b, t, d).ok_or_else(|| fail(d, t))?;
                bh = continue_in_tau(&bh, t, h).ok_or_else(|| fail(h, t))?;
            }
            let (d, m, h) = predict(p, tau);
            (d, m, h, b, bh)
        }
        None => {
            let (d, m, h) = cold_prediction(tau);
            let b0 = base_state(tau, d)?;
            let b = base::solve_from(&b0, tau, d, continuation::BASE_TOL)
                .ok_or_else(|| fail(d, tau))?;
            let bh =
                base::solve_from(&b, tau, h, continuation::BASE_TOL).ok_or_else(|| fail(h, tau))?;
            (d, m, h, b, bh)
        }
    };
    let _ = (d_pred, h_pred);
    let (hoop, hoop_base, hoop_solves) = continuation::hoop_onset_chain(hoop_start)?;
    let mut chain = continuation::Chain::new(reference);
    let slope_pred = prev.map(|p| p.lambda_slope);
    let (dcc, mc, lambda_slope) = chain.continuous_minimum(d_pred, m_pred, slope_pred)?;
    let lo = mc.floor().max(2.0);
    let hi = lo + 1.0;
    let (dlo, _) = chain.neutral_near(lo, dcc)?;
    let (dhi, _) = chain.neutral_near(hi, dcc)?;
    let (m_c, delta_c) = if dlo <= dhi { (lo, dlo) } else { (hi, dhi) };
    let jc = chain.at(delta_c)?;
    let base = chain.exported(jc);
    let trend = match prev {
        Some(p) if (tau / p.tau - 1.0).abs() > 1e-3 => {
            let lr = (tau / p.tau).ln();
            let rate = |a: f64, b: f64| (a / b).ln() / lr;
            Trend {
                excess: rate(dcc - DELTA_MEMBRANE, p.delta_c_continuous - DELTA_MEMBRANE),
                m: rate(mc, p.m_c_continuous),
                hoop: rate(DELTA_MEMBRANE - hoop, DELTA_MEMBRANE - p.hoop_onset),
            }
        }
        Some(p) => p.trend,
        None => COLD_TREND,
    };
    let trend = if [trend.excess, trend.m, trend.hoop]
        .iter()
        .all(|v| v.is_finite())
    {
        trend
    } else {
        COLD_TREND
    };
    Ok(StabilityOnset {
        tau,
        delta_c,
        m_c: m_c as u32,
        m_c_continuous: mc,
        delta_c_continuous: dcc,
        hoop_onset: hoop,
        neutral: vec![(lo, dlo), (mc, dcc), (hi, dhi)],
        eigen_solves: chain.eigen_solves,
        base_solves: chain.base_solves + hoop_solves,
        base,
        hoop_base,
        trend,
        lambda_slope,
    })
}

/// The onsets at the values `taus` (in their order, e.g. a range), on `threads` threads:
/// thread k takes the k-th of `threads` contiguous blocks of the values and continues each
/// value from the one before it ([`onset_from`]; the first of a block from nothing), so a
/// value's neighbour in a chain is its neighbour in the range, and the predictions of the
/// continuation are those of a sequential run (interleaved chains, with steps `threads`
/// times longer, took 3 more eigenvalue solves per τ over 26.2…378 on 2 threads). A cold
/// start costs most at small τ (0.84 s CPU at τ = 26.2, 0.29 s at 90, against ~0.15 s for
/// a continued value). `progress(done)` is called after each onset (from the worker
/// threads). The first failure in the order of `taus` is returned.
pub fn onset_sweep<P: Fn(usize) + Sync>(
    taus: &[f64],
    threads: usize,
    progress: P,
) -> Result<Vec<StabilityOnset>, TheoryError> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let threads = threads.clamp(1, taus.len().max(1));
    let done = AtomicUsize::new(0);
    let n = taus.len();
    let chain = |k: usize| -> Vec<(usize, Result<StabilityOnset, TheoryError>)> {
        let mut out = Vec::new();
        let mut prev: Option<StabilityOnset> = None;
        let block = k * n / threads..(k + 1) * n / threads;
        for (i, &tau) in taus.iter().enumerate().take(block.end).skip(block.start) {
            let r = onset_from(tau, prev.as_ref());
            progress(done.fetch_add(1, Ordering::Relaxed) + 1);
            let failed = r.is_err();
            prev = r.as_ref().ok().cloned();
            out.push((i, r));
            if failed {
                break;
            }
        }
        out
    };
    let mut all: Vec<(usize, Result<StabilityOnset, TheoryError>)> = if threads == 1 {
        chain(0)
    } else {
        std::thread::scope(|sc| {
            let hs: Vec<_> = (0..threads).map(|k| sc.spawn(move || chain(k))).collect();
            hs.into_iter()
                .flat_map(|h| h.join().expect("a stability worker thread panicked"))
                .collect()
        })
    };
    all.sort_by_key(|e| e.0);
    let mut res = Vec::with_capacity(taus.len());
    for (i, r) in all {
        if i != res.len() {
            break;
        }
        res.push(r?);
    }
    if res.len() < taus.len() {
        // A chain stopped at its failure; the failure came before the first missing value.
        return Err(TheoryError::NotApplicable(format!(
            "no onset at tau = {}",
            taus[res.len()]
        )));
    }
    Ok(res)
}

/// The neutral curve Δ_n(m; τ) at the integers `ms` (each ≥ 2), in the order given, each
/// continued from the previous one (the first from the onset). The mode mesh is rebuilt
/// from a state refined at the current depth whenever Δ has moved by more than 2 % from
/// the reference of the mesh. Returns (m, Δ_n) pairs.
pub fn neutral_curve(on: &StabilityOnset, ms: &[u32]) -> Result<Vec<(u32, f64)>, TheoryError> {
    let mut chain = continuation::Chain::new(on.base.clone());
    let mut d = on.delta_c;
    let mut out = Vec::with_capacity(ms.len());
    for &m in ms {
        check_m(m as f64)?;
        let (dn, j) = chain.neutral(m as f64, d)?;
        d = dn;
        if (d / chain.grid.reference().delta - 1.0).abs() > 0.02 {
            let b = base::solve_from(&chain.exported(j), on.tau, d, continuation::BASE_TOL)
                .ok_or_else(|| {
                    TheoryError::NotApplicable(format!(
                        "no axisymmetric base state at tau = {}, Delta = {d}",
                        on.tau
                    ))
                })?;
            chain = continuation::Chain::new(b);
            // Re-solve on the new mesh.
            d = chain.neutral(m as f64, d)?.0;
        }
        out.push((m, d));
    }
    Ok(out)
}

/// Δ_n(m; τ) by the banded method ([`banded`]), the states solved on the mesh of `b` (a
/// base state at a depth near Δ_n), with the mode window cut at `truncation` when given.
pub fn neutral_depth(b: &BaseState, m: f64, truncation: Option<f64>) -> Result<f64, TheoryError> {
    check_m(m)?;
    let mut chain = continuation::Chain::new(b.clone());
    chain.grid.truncation = truncation;
    Ok(chain.neutral(m, b.delta)?.0)
}

/// As [`neutral_depth`] with the mesh step factor `step` (see [`banded::STEP`]), for the
/// convergence study.
pub fn neutral_depth_with_step(b: &BaseState, m: f64, step: f64) -> Result<f64, TheoryError> {
    check_m(m)?;
    let mut chain = continuation::Chain::new(b.clone());
    chain.grid.step = step;
    Ok(chain.neutral(m, b.delta)?.0)
}

/// As [`neutral_depth`] with the band widened by `k`/m (see [`banded::window_widening`]),
/// for the window study.
pub fn neutral_depth_with_window(b: &BaseState, m: f64, k: f64) -> Result<f64, TheoryError> {
    check_m(m)?;
    let mut chain = continuation::Chain::new(b.clone());
    chain.grid.k_window = k;
    Ok(chain.neutral(m, b.delta)?.0)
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
