//! The axisymmetric pressurized shell **with bending** (finite τ), no wrinkles.
//!
//! # Equations
//!
//! The dimensionless shallow-shell equations of the SI, eqs. (2) [fvk1:p>0] and (3) [fvk2:p>0]
//! (ρ = r/ℓ_p, Z = Rζ/ℓ_p², Ψ = ψ/(pRℓ_p), F = f/(pℓ_p²), Δ = δR/ℓ_p²):
//!
//! ```text
//!   τ⁻²∇⁴Z + (1/ρ)(ρΨ)' − (1/ρ)(ΨZ')' = 1 − (F/2π) δ(ρ)/ρ,        (fvk1:p>0)
//!   ρ[(1/ρ)(ρΨ)']' = ρZ' − Z'²/2,                                 (fvk2:p>0)
//!   Z(0) = −Δ, Z'(0) = 0, u_r(0) = 0,   Z → 0, Ψ ~ ρ/2 (ρ → ∞).
//! ```
//!
//! # Force balance on a disc
//!
//! Multiplying (fvk1:p>0) by ρ and integrating from 0 (ρΨ → 0, ΨZ' → 0, ∫ δ(ρ) dρ = 1)
//! gives, with `M = ∇²Z = Z'' + Z'/ρ` and `θ = Z'`,
//!
//! ```text
//!   τ⁻² ρ M' + ρΨ − Ψθ = ρ²/2 − F/(2π).
//! ```
//!
//! Near 0, `τ⁻²ρM' → −F/(2π)`: `M ≈ −c ln ρ + M₀`, `c = τ²F/(2π)` (the plate Green's function
//! `Z ≈ −(c/4)ρ² ln ρ`).
//!
//! # The first-order system that is solved: s = ln ρ
//!
//! With `P = Ψ/ρ = σ_rr`, `Q = Ψ' = σ_θθ`, `D = Q − P` ((fvk2:p>0) reads
//! `ρ(P + Q)' = ρθ − θ²/2` and `P' = D/ρ`), in the variable `s = ln ρ` (′ now d/dρ):
//!
//! ```text
//!   dZ/ds = ρθ,   dθ/ds = ρM − θ,   dM/ds = τ²ρ[ρ/2 − ρP + Pθ] − c,
//!   dP/ds = D,    dD/ds = ρθ − θ²/2 − 2D.
//! ```
//!
//! The point-load logarithms become smooth functions of s (`ρ² ln ρ = s e^{2s}`), and no
//! term divides by ρ. To avoid the cancellation `ρ/2 − ρP ≈ F/(2πρ)` (times τ²ρ, it loses
//! all digits far out at large τ), the stresses are carried as deviations from the exact
//! membrane far field, regularised at 0 with `φ(ρ) = (1 − e^{−ρ²})/ρ²` (= 1/ρ² up to
//! exponentially small terms), `a = F/(2π)`:
//!
//! ```text
//!   P = 1/2 − aφ + p̃,   D = d̃ − aβ,  β = dφ/ds;
//!   dM/ds = −c e^{−ρ²} − τ²ρ² p̃ + τ²ρPθ,   dp̃/ds = d̃,
//!   dd̃/ds = ρθ − θ²/2 − 2d̃ − 4aρ² e^{−ρ²}.
//! ```
//!
//! Unknowns `y = (Z, θ, M, p̃, d̃)` on `[ln ρ₀, ln ρ∞]`, parameter F (or Δ when F is
//! prescribed). The right-hand side and its Jacobian are analytic.
//!
//! *Core* (`ρ₀ = 1e-8 min(1, τ^(−3/2))`, far inside the bending layer, whose width is ~1/τ in
//! the linear regime and ~τ^(−3/2) where the point load's own membrane tension dominates):
//! the plate expansion `M = −c ln ρ + M₀`, integrated, gives
//!
//! ```text
//!   θ = ρ(M + c/2)/2,   Z = −Δ + ρ²(M + c)/4,   D = ρθ/4 + cρ²/32,
//! ```
//!
//! imposed at ρ₀ with M = M(ρ₀) (neglected terms are O(τ²ρ₀²(1 + P)) relative, below
//! rounding). They carry `Z(0) = −Δ`, `Z'(0) = 0` and regularity of Ψ. The radial
//! displacement `u_r = ρ(Q − νP − Z)` (SI eq. (59) [Utensile]) then vanishes at 0 for every ν,
//! because P, Q and Z are finite there: the homogeneous solutions of the Ψ-equation are ρ and
//! 1/ρ, and the 1/ρ one (P = −Q = A/ρ², ρΨ' − νΨ = −(1 + ν)A/ρ) is exactly what regularity
//! (D → 0) excludes. So ν enters only u_r, never F(Δ).
//!
//! *Far field* (ρ = ρ∞). The exact membrane state `Z = 0`, `Ψ₀ = ρ/2 − F/(2πρ)` satisfies
//! both equations. With `ψ̃ = Ψ − Ψ₀`, (fvk2:p>0) integrates exactly to
//! `ψ̃' + ψ̃/ρ − Z = ∫_ρ^∞ θ²/(2s) ds`, exponentially small, so we impose
//! `Z = ψ̃' + ψ̃/ρ`. Linearised, with `T = Ψ₀/ρ = 1/2 − F/(2πρ∞²)` and the
//! 1/ρ terms dropped, `v = (θ, M, ψ̃, ψ̃')` obeys `v' = A v`,
//!
//! ```text
//!   θ' = M,  M' = τ²(Tθ − ψ̃),  ψ̃'' = θ,      λ⁴ − τ²T λ² + τ² = 0
//! ```
//!
//! (T = 1/2: `λ⁴ − (τ²/2)λ² + τ² = 0`). The left eigenvector of λ is
//! `w(λ) = (λ, 1, −τ²/λ, −τ²/λ²)`. The two growing roots λ₁, λ₂ are the roots of
//! `λ² − σλ + τ = 0` with `σ = √(τ²T + 2τ)` (λ₁λ₂ = τ, λ₁² + λ₂² = τ²T), the decaying ones
//! those of `λ² + σλ + τ = 0`. Instead of the real and imaginary parts of `w(λ₁)` (τ < 4) or
//! `w(λ₁), w(λ₂)` (τ > 4) — which degenerate at τ = 4, a double root — we impose the
//! equivalent span `{w(λ₁) + w(λ₂), (w(λ₁) − w(λ₂))/(λ₁ − λ₂)}`, real and continuous for all
//! τ > 0; after one row operation:
//!
//! ```text
//!   θ + τψ̃ + σψ̃' = 0,     M − τσψ̃ − τ(τT + 1)ψ̃' = 0.
//! ```
//!
//! (Check: on a decaying right eigenvector `(λ², λ³, 1, λ)`, `λ² + σλ + τ = 0`, both
//! vanish.) The neglected terms are O(1/ρ∞) in the coefficients and O(θ²) in the first
//! condition; both put an error `~ exp(−2μρ∞)` into F, where μ is the slowest decay rate
//! ([`BendingShell::slowest_decay_rate`]); the default ρ∞ ([`BendingShell::default_rho_inf`])
//! puts it far below rounding (test `truncation_error_decays_exponentially`).
//!
//! # Why not the regularised formulation in ρ
//!
//! A first version subtracted the singularity in ρ (`N = M + cℓ`, `θ̂ = θ − G`,
//! `ℓ = ln(κρ/(1+κρ))`, `G = −(c/2)ρℓ`, with the singular term of the solver). Its algebra is
//! right, but with a residual-controlled collocation solver it fails for τ ≳ 300: (i) the
//! explicit `ρ ln ρ` of G still enters Z', P' and Q' (Z, P, Q keep `ρ² ln ρ` terms), so the
//! residual on the first interval falls only like `~0.01 c h`, while rounding of the O(1)
//! values of Z, P, Q gives a residual `ε|y|/h`; the floor `2√(0.01cε)` exceeds 1e-8 once
//! `c = τ²F/(2π) ≳ 10²`, and the refinement runs away towards ρ = 0; (ii) `(Q − P)/ρ` with P
//! and Q both ≈ 1/2 cancels catastrophically near 0 (hence D); (iii) with κ = 1,
//! `G(∞) = τ²F/(4π)` makes θ = θ̂ + G a difference of ~10⁷-sized numbers at τ = 3000.
//!
//! # The linear stiffness (the test of `tests::linear_stiffness_*`)
//!
//! Linearising about `Ψ = ρ/2` (compatibility then gives `(1/ρ)(ρψ̃)' = Z`):
//! `τ⁻²∇⁴Z − ½∇²Z + Z = −(F/2π) δ(ρ)/ρ`. The Hankel transform `Ẑ(k) = ∫ Z J₀(kρ) ρ dρ`
//! (∇² → −k², δ(ρ)/ρ → 1) gives `(k⁴/τ² + k²/2 + 1) Ẑ = −F/(2π)`, so
//!
//! ```text
//!   Δ = −Z(0) = (F/2π) ∫₀^∞ k dk/(k⁴/τ² + k²/2 + 1) = (F/2π)(τ²/2) ∫₀^∞ dq/((q + q₁)(q + q₂)),
//! ```
//!
//! `q₁,₂ = (τ²/4)(1 ∓ s)`, `s = √(1 − 16/τ²)`; `∫ = ln(q₂/q₁)/(q₂ − q₁) = 2 artanh(s)/((τ²/2)s)`:
//!
//! ```text
//!   F/Δ = π s/artanh s   (τ > 4),    π (τ = 4),    π s'/arctan s',  s' = √(16/τ² − 1)  (τ < 4).
//! ```
//!
//! As τ → 0, `s' ≈ 4/τ`, `arctan s' → π/2`, so `F/Δ → 8/τ`; dimensionally
//! `f/δ = (F/Δ) pR = 8pR/τ = 8√(YB)/R = 4Et²/(R√(3(1−ν²)))`, Reissner's stiffness of the
//! pressureless shell. As τ → ∞, `F/Δ ≈ π/ln(τ/2) → 0` (the membrane has no linear stiffness).

pub(crate) mod equations;
mod ladder;

use crate::model::{
    check_poisson, check_positive, check_tolerance, Control, Model, ModelSolution, Profiles,
};
use crate::onset::{hoop_stress_onset, Bracket, Onset};
use crate::TheoryError;
use equations::{stresses, ID, IP, ITH, IZ};
use shellindent_bvp::{Solution, Stats, Status};
use std::f64::consts::PI;

/// The axisymmetric shell with bending: dimensionless pressure τ = pR²/√(YB), Poisson
/// ratio ν (which enters only the radial displacement) and the solver tolerance.
#[derive(Debug, Clone)]
pub struct BendingShell {
    tau: f64,
    nu: f64,
    tol: f64,
    rho_inf: Option<f64>,
}

/// One solution of the bending model. Profiles are on the solver's final mesh.
#[derive(Debug, Clone)]
pub struct BendingSolution {
    pub tau: f64,
    pub nu: f64,
    /// Indentation depth Δ = δR/ℓ_p².
    pub delta: f64,
    /// Indentation force F = f/(pℓ_p²).
    pub force: f64,
    /// Truncation radius used.
    pub rho_inf: f64,
    /// ρ, Z = Rζ/ℓ_p², Z', Ψ = ρσ_rr, σ_rr, σ_θθ (in units of pR) and
    /// U_r = ρ(Ψ' − νΨ/ρ − Z) (SI eq. (59) [Utensile]) on the mesh, the limits at ρ = 0 first.
    pub profile: Profiles,
    /// Minimum of σ_θθ over ρ and where it is attained.
    pub min_hoop_stress: f64,
    pub min_hoop_at: f64,
    pub status: Status,
    pub message: String,
    pub stats: Stats,
    /// The solver's solution in s = ln ρ, y = (Z, θ, M, P, D).
    raw: Solution,
}

impl BendingSolution {
    /// F/Δ.
    pub fn stiffness(&self) -> f64 {
        self.force / self.delta
    }
    /// Z, Z', σ_rr, σ_θθ at any ρ in [0, ρ∞] (from the C¹ cubic of the solver in ln ρ;
    /// below the core radius ρ₀ the values at ρ₀, which differ from the limits at 0 by
    /// O(τ²ρ₀²)).
    pub fn eval(&self, rho: f64) -> [f64; 4] {
        let (a, b) = self.raw.interpolant.domain();
        let s = if rho > 0.0 { rho.ln().clamp(a, b) } else { a };
        let y = self.raw.eval(s);
        let (pp, dd) = stresses(self.force, s.exp(), y[IP], y[ID]);
        [y[IZ], y[ITH], pp, pp + dd]
    }
    /// The core radius ρ₀ where the plate expansion is imposed.
    pub fn core_radius(&self) -> f64 {
        self.raw.x[0].exp()
    }
    /// The annulus `[ρ₁, ρ₂]` where σ_θθ < 0, or `None`: bracketed by the first and last
    /// compressive mesh nodes, its ends found by Brent's method on the interpolant.
    pub fn compressive_zone(&self) -> Option<(f64, f64)> {
        if self.min_hoop_stress >= 0.0 {
            return None;
        }
        let (rho, stt) = (&self.profile.rho, &self.profile.sigma_tt);
        let hoop = |r: f64| self.eval(r)[3];
        let i = stt.iter().position(|&v| v < 0.0)?;
        let j = stt.iter().rposition(|&v| v < 0.0)?;
        let end =
            |pos: f64, neg: f64| crate::onset::sign_change(hoop, pos, neg, 1e-15 * (1.0 + neg));
        let lo = if i > 0 {
            end(rho[i - 1], rho[i])?
        } else {
            rho[0]
        };
        let hi = if j + 1 < rho.len() {
            end(rho[j + 1], rho[j])?
        } else {
            rho[j]
        };
        Some((lo, hi))
    }
}

/// The linear stiffness `F/Δ` of the pressurized shell with bending, as Δ → 0 (see the
/// module documentation): `π s/artanh s`, `s = √(1 − 16/τ²)` for τ > 4, and
/// `π s'/arctan s'`, `s' = √(16/τ² − 1)` for τ < 4.
pub fn linear_stiffness(tau: f64) -> f64 {
    let r = 16.0 / (tau * tau);
    if (r - 1.0).abs() < 1e-12 {
        PI
    } else if r < 1.0 {
        let s = (1.0 - r).sqrt();
        PI * s / s.atanh()
    } else {
        let s = (r - 1.0).sqrt();
        PI * s / s.atan()
    }
}

impl BendingShell {
    /// A shell with dimensionless pressure τ > 0 and Poisson ratio ν ∈ (−1, 0.5).
    /// The solver tolerance is 1e-6 ([`Self::with_tol`] changes it).
    pub fn new(tau: f64, nu: f64) -> Result<Self, TheoryError> {
        check_positive("the dimensionless pressure τ", tau)?;
        check_poisson(nu)?;
        Ok(BendingShell {
            tau,
            nu,
            tol: 1e-6,
            rho_inf: None,
        })
    }

    /// The same shell solved to the relative tolerance `tol` ∈ [1e-12, 1e-2] (the
    /// solver's RMS residual tolerance). Measured at τ = 52.5, Δ = 4: F = 6.4941189957
    /// (tol 1e-5), 6.4941190375 (1e-6), 6.4941190405 (1e-8), 6.4941190405 (1e-9); at
    /// τ ≳ 1000 a tol below 1e-6 costs many refinement rounds (the far field is stiff there,
    /// rates ~τ/√2). At small Δ the residual control is effectively absolute, so the relative
    /// error of F grows like tol/Δ (Δ = 1e-4 needs tol ≈ 1e-10 for F/Δ to 1e-8).
    pub fn with_tol(mut self, tol: f64) -> Result<Self, TheoryError> {
        check_tolerance(tol)?;
        self.tol = tol;
        Ok(self)
    }

    /// Use a fixed truncation radius instead of the default (see [`Self::default_rho_inf`]).
    /// `rho_inf` must be at least two decay lengths, `2/μ` ([`Self::slowest_decay_rate`]).
    pub fn with_rho_inf(mut self, rho_inf: f64) -> Result<Self, TheoryError> {
        let min = 2.0 / self.slowest_decay_rate();
        if !(rho_inf.is_finite() && rho_inf >= min) {
            return Err(TheoryError::NotApplicable(format!(
                "the truncation radius ρ∞ = {rho_inf} must be finite and at least two decay lengths, {min} at τ = {}",
                self.tau
            )));
        }
        self.rho_inf = Some(rho_inf);
        Ok(self)
    }

    /// τ.
    pub fn tau(&self) -> f64 {
        self.tau
    }
    /// ν.
    pub fn nu(&self) -> f64 {
        self.nu
    }

    /// The onset of hoop compression (Δ_c, ρ_c, F_c): bracketed by continuation from Δ = 1
    /// in steps of 10 %, then found by Brent's method on min σ_θθ(Δ) to `xtol` in Δ
    /// ([`crate::onset::hoop_stress_onset`]). (The membrane values, τ → ∞, are
    /// Δ_c ≈ 2.52, r_c ≈ 0.57 ℓ_p.)
    pub fn onset(&self, xtol: f64) -> Result<Onset<BendingSolution>, TheoryError> {
        hoop_stress_onset(
            self,
            Bracket::Search {
                from: 1.0,
                factor: 1.1,
                up_to: 1e3,
            },
            xtol,
        )
    }

    /// The core radius ρ₀ = 1e-8 min(1, τ^(−3/2)), far inside the bending layer (width ~1/τ
    /// in the linear regime, ~τ^(−3/2) where the point load's own membrane tension
    /// dominates), so that the neglected terms O(τ²ρ₀²(1 + P)) of the core expansion are
    /// below rounding.
    fn core_radius(&self) -> f64 {
        equations::core_radius(self.tau)
    }

    /// The slowest far-field decay rate μ: the smallest real part of the decaying roots of
    /// `λ⁴ − (τ²/2)λ² + τ² = 0`, i.e. of `λ² + σλ + τ = 0`, `σ = √(τ²/2 + 2τ)`.
    pub fn slowest_decay_rate(&self) -> f64 {
        equations::slowest_decay_rate(self.tau)
    }

    /// The default truncation radius for depth Δ (or force F ≈ πΔ): the deformed region
    /// (the mirror-buckling ridge sits at ρ = √Δ) plus 15 decay lengths 1/μ, so that the
    /// truncation error `~ exp(−2μ(ρ∞ − ρ_ridge))` is below 1e-12.
    pub fn default_rho_inf(&self, delta: f64) -> f64 {
        equations::default_rho_inf(self.tau, delta)
    }

    fn rho_inf_for(&self, control: Control) -> f64 {
        if let Some(r) = self.rho_inf {
            return r;
        }
        let delta = match control {
            Control::Depth(d) => d,
            Control::Force(f) => f / PI,
        };
        self.default_rho_inf(delta)
    }
}

impl Model for BendingShell {
    type Solution = BendingSolution;

    fn name(&self) -> String {
        format!("the shell with bending (τ = {})", self.tau)
    }

    fn tol(&self) -> f64 {
        self.tol
    }

    /// Solve at prescribed depth Δ > 0 (the unknown is F) or force F > 0 (the unknown is
    /// Δ), SI eqs. (2) [fvk1:p>0], (3) [fvk2:p>0].
    ///
    /// `guess`: a previous solution (any Δ, same or other τ) for continuation; without one,
    /// or when the direct solve fails, the depth is reached by a continuation ladder (and a
    /// large τ by continuation in τ). The tolerance is the model's ([`BendingShell::with_tol`]).
    fn solve(
        &self,
        control: Control,
        guess: Option<&BendingSolution>,
    ) -> Result<BendingSolution, TheoryError> {
        control.check()?;
        self.solve_controlled(control, guess)
    }
}

impl ModelSolution for BendingSolution {
    fn depth(&self) -> f64 {
        self.delta
    }
    fn force(&self) -> f64 {
        self.force
    }
    fn profiles(&self) -> Profiles {
        self.profile.clone()
    }
    fn hoop_minimum(&self) -> (f64, f64) {
        (self.min_hoop_stress, self.min_hoop_at)
    }
    fn hoop_zone(&self) -> Option<(f64, f64)> {
        self.compressive_zone()
    }
    fn stats(&self) -> &Stats {
        &self.stats
    }
}

#[cfg(test)]
mod tests;
