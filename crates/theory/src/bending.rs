//! The axisymmetric pressurized shell **with bending** (finite τ), no wrinkles.
//!
//! # Equations
//!
//! The dimensionless shallow-shell equations of the SI, eqs. (fvk1:p>0) and (fvk2:p>0)
//! (ρ = r/ℓ_p, Z = Rζ/ℓ_p², Ψ = ψ/(pRℓ_p), F = f/(pℓ_p²), Δ = δR/ℓ_p²):
//!
//! ```text
//!   τ⁻²∇⁴Z + (1/ρ)(ρΨ)' − (1/ρ)(ΨZ')' = 1 − (F/2π) δ(ρ)/ρ,        (fvk1:p>0)
//!   ρ[(1/ρ)(ρΨ)']' = ρZ' − Z'²/2,                                 (fvk2:p>0)
//!   Z(0) = −Δ, Z'(0) = 0, u_r(0) = 0,   Z → 0, Ψ ~ ρ/2 (ρ → ∞).
//! ```
//!
//! # A regular first-order system
//!
//! *Force balance on a disc.* Multiplying (fvk1:p>0) by ρ and integrating from 0 (ρΨ → 0,
//! ΨZ' → 0, ∫ δ(ρ) dρ = 1) gives, with `M = ∇²Z = Z'' + Z'/ρ` and `θ = Z'`,
//!
//! ```text
//!   τ⁻² ρ M' + ρΨ − Ψθ = ρ²/2 − F/(2π).
//! ```
//!
//! *The point-load singularity.* Near 0, `τ⁻²ρM' → −F/(2π)`, so `M ≈ −c ln ρ`,
//! `c = τ²F/(2π)`, the plate Green's function `Z ≈ −(c/4)ρ² ln ρ`. We subtract it with
//!
//! ```text
//!   ℓ(ρ) = ln(κρ/(1 + κρ))      (= ln ρ + ln κ + O(ρ) at 0,   → −1/(κρ) at ∞),
//!   N = M + c ℓ,   θ̂ = θ − G,   G = −(c/2) ρ ℓ(ρ),
//! ```
//!
//! using `(1/ρ)(ρG)' = −cℓ − c/(2(1+κρ))` and `ℓ' = 1/(ρ(1+κρ))`:
//!
//! ```text
//!   Z' = θ = θ̂ + G,
//!   θ̂' = N + c/(2(1+κρ)) − θ̂/ρ,
//!   N' = τ²[ρ/2 − Ψ + Pθ] − cκ/(1+κρ),                 Ψ = ρP,
//!   P' = (Q − P)/ρ,                                     P = Ψ/ρ = σ_rr,
//!   Q' = θ − θ²/(2ρ) − (Q − P)/ρ,                        Q = Ψ' = σ_θθ,
//! ```
//!
//! the last two being (fvk2:p>0) written with `(1/ρ)(ρΨ)' = P + Q`. The scale κ of the
//! regularisation is ours: the brief's κ = 1 leaves `G(∞) = c/2 = τ²F/(4π)` and
//! `N ≈ −c/ρ` far out, so θ = θ̂ + G and M = N − cℓ would be differences of numbers of size
//! τ²F (≈ 10⁷ at τ = 3000), cancelling 7 digits. With `κ = max(τ², 1)`, `G(∞) = F/(4π)`
//! and the subtraction acts inside the bending layer only.
//!
//! Unknowns `y = (Z, θ̂, N, P, Q)`, parameter F (or Δ when the force is prescribed), the
//! singular term `S y/ρ` with `S[θ̂][θ̂] = −1`, `S[P][P] = −1`, `S[P][Q] = 1`, `S[Q][P] = 1`,
//! `S[Q][Q] = −1` (`I − S` is invertible: blocks 2 and [[2, −1], [−1, 2]]). At ρ = 0 the
//! terms `ρ ln ρ` and `θ²/ρ` take their limits 0 (θ(0) = 0); Ψθ/ρ is evaluated as Pθ.
//!
//! *Conditions at 0*: `Z = −Δ`, `θ̂ = 0`, `P − Q = 0` (the last two are `S y(0) = 0`).
//! `θ̂(0) = 0` gives `Z'(0) = 0` because `G(0) = 0`. The radial displacement
//! `u_r = ρ(Q − νP − Z)` (SI eq. (Utensile)) then vanishes at 0 for every ν because P, Q and
//! Z are finite there: the homogeneous solutions of the Ψ-equation are ρ and 1/ρ, and the
//! 1/ρ one (P = −Q = A/ρ², for which ρΨ' − νΨ = −(1 + ν)A/ρ diverges) is exactly the one
//! that `P(0) = Q(0)` with P, Q finite excludes. So ν enters only u_r, never F(Δ).
//!
//! *Far field* (ρ = ρ∞). The exact membrane state `Z = 0`, `Ψ₀ = ρ/2 − F/(2πρ)` satisfies
//! both equations. With `ψ̃ = Ψ − Ψ₀`, (fvk2:p>0) integrates exactly to
//! `ψ̃' + ψ̃/ρ − Z = ∫_ρ^∞ θ²/(2s) ds`, exponentially small, so we impose
//! `Z = ψ̃' + ψ̃/ρ = P + Q − 1`. Linearised, with `T = Ψ₀/ρ = 1/2 − F/(2πρ∞²)` and the
//! 1/ρ terms dropped, `v = (θ, M, ψ̃, ψ̃')` obeys `v' = A v`,
//!
//! ```text
//!   θ' = M,  M' = τ²(Tθ − ψ̃),  ψ̃'' = θ,      λ⁴ − τ²T λ² + τ² = 0
//! ```
//!
//! (T = 1/2: the brief's `λ⁴ − (τ²/2)λ² + τ² = 0`). The left eigenvector of λ is
//! `w(λ) = (λ, 1, −τ²/λ, −τ²/λ²)`. The two growing roots λ₁, λ₂ are the roots of
//! `λ² − σλ + τ = 0` with `σ = √(τ²T + 2τ)` (λ₁λ₂ = τ, λ₁² + λ₂² = τ²T), the decaying ones
//! those of `λ² + σλ + τ = 0`. Instead of real and imaginary parts of `w(λ₁)` (τ < 4) or
//! `w(λ₁), w(λ₂)` (τ > 4) — which degenerate at τ = 4, a double root — we impose the
//! equivalent span `{w(λ₁) + w(λ₂), (w(λ₁) − w(λ₂))/(λ₁ − λ₂)}`, which is real and
//! continuous for all τ > 0; after one row operation:
//!
//! ```text
//!   θ + τψ̃ + σψ̃' = 0,     M − τσψ̃ − τ(τT + 1)ψ̃' = 0.
//! ```
//!
//! (Check: on a decaying right eigenvector `(λ², λ³, 1, λ)`, `λ² + σλ + τ = 0`, both
//! vanish.) The neglected terms are O(1/ρ∞) in the coefficients and O(θ²) in the first
//! condition; both put an error `~ exp(−2μρ∞)` into F, where μ is the slowest decay rate
//! ([`BendingShell::slowest_decay_rate`]); the default ρ∞ makes it < 1e-12.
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

use shellindent_bvp::{solve, BvpError, BvpProblem, Guess, Options, Solution, Stats, Status};
use std::f64::consts::PI;

/// Bad input or a failed solve of the bending model.
#[derive(Debug, Clone, thiserror::Error)]
pub enum BendingError {
    #[error("tau = {value} must be a finite number > 0")]
    Tau { value: f64 },
    #[error("nu = {value} must lie in (-1, 0.5)")]
    Nu { value: f64 },
    #[error("the indentation depth Delta = {value} must be a finite number > 0")]
    Depth { value: f64 },
    #[error("the indentation force F = {value} must be a finite number > 0")]
    Force { value: f64 },
    #[error("tol = {value} must be a finite number in [1e-12, 1e-2]")]
    Tolerance { value: f64 },
    #[error("the truncation radius rho_inf = {value} must be finite and at least {min}")]
    Truncation { value: f64, min: f64 },
    #[error("the boundary-value solver did not converge at {control} ({status:?}): {message}")]
    NotConverged {
        /// What was prescribed, e.g. `Delta = 4`.
        control: String,
        status: Status,
        message: String,
        stats: Stats,
    },
    #[error("the boundary-value solver rejected its input: {0}")]
    Solver(#[from] BvpError),
}

/// What is prescribed.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Control {
    /// Δ prescribed, F the unknown parameter.
    Depth(f64),
    /// F prescribed, Δ the unknown parameter.
    Force(f64),
}

impl Control {
    fn describe(self) -> String {
        match self {
            Control::Depth(d) => format!("Delta = {d}"),
            Control::Force(f) => format!("F = {f}"),
        }
    }
}

/// The axisymmetric shell with bending: dimensionless pressure τ = pR²/√(YB) and Poisson
/// ratio ν (which enters only the radial displacement).
#[derive(Debug, Clone)]
pub struct BendingShell {
    tau: f64,
    nu: f64,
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
    /// Mesh ρ.
    pub rho: Vec<f64>,
    /// Z = Rζ/ℓ_p².
    pub z: Vec<f64>,
    /// Z'.
    pub slope: Vec<f64>,
    /// Airy function Ψ = ρ σ_rr.
    pub psi: Vec<f64>,
    /// σ_rr = Ψ/ρ (in units of pR).
    pub sigma_rr: Vec<f64>,
    /// σ_θθ = Ψ' (in units of pR).
    pub sigma_tt: Vec<f64>,
    /// Radial displacement U_r = ρ(Ψ' − νΨ/ρ − Z), SI eq. (Utensile).
    pub u_r: Vec<f64>,
    /// Minimum of σ_θθ over ρ and where it is attained.
    pub min_hoop_stress: f64,
    pub min_hoop_at: f64,
    pub status: Status,
    pub message: String,
    pub stats: Stats,
    raw: Solution,
    kappa: f64,
}

impl BendingSolution {
    /// F/Δ.
    pub fn stiffness(&self) -> f64 {
        self.force / self.delta
    }
    /// Z, Z', σ_rr, σ_θθ at any ρ in [0, ρ∞] (from the C¹ cubic of the solver).
    pub fn eval(&self, rho: f64) -> [f64; 4] {
        let y = self.raw.eval(rho);
        let c = self.tau * self.tau * self.force / (2.0 * PI);
        [y[IZ], y[ITH] + c * g1(self.kappa, rho), y[IP], y[IP] + y[ID]]
    }
}

/// `−(ρ/2) ℓ(ρ) = (ρ/2) ln(1 + 1/(κρ))`, 0 at ρ = 0.
fn g1(kappa: f64, rho: f64) -> f64 {
    if rho <= 0.0 {
        0.0
    } else {
        0.5 * rho * (1.0 / (kappa * rho)).ln_1p()
    }
}

/// `ℓ(ρ) = −ln(1 + 1/(κρ))` for ρ > 0.
fn ell(kappa: f64, rho: f64) -> f64 {
    -(1.0 / (kappa * rho)).ln_1p()
}

/// The boundary-value problem on `[0, ρ∞]`; `y = (Z, θ̂, N, P, Q)`.
struct ShellProblem {
    tau: f64,
    kappa: f64,
    rho_inf: f64,
    control: Control,
}

const IZ: usize = 0;
const ITH: usize = 1;
const IN: usize = 2;
const IP: usize = 3;
const ID: usize = 4;

impl ShellProblem {
    fn force(&self, p: &[f64]) -> f64 {
        match self.control {
            Control::Depth(_) => p[0],
            Control::Force(f) => f,
        }
    }
    fn depth(&self, p: &[f64]) -> f64 {
        match self.control {
            Control::Depth(d) => d,
            Control::Force(_) => p[0],
        }
    }
    /// dc/dp: τ²/2π when the parameter is F, 0 when it is Δ.
    fn dc_dp(&self) -> f64 {
        match self.control {
            Control::Depth(_) => self.tau * self.tau / (2.0 * PI),
            Control::Force(_) => 0.0,
        }
    }
}

impl BvpProblem for ShellProblem {
    fn dimension(&self) -> usize {
        5
    }
    fn parameters(&self) -> usize {
        1
    }
    fn rhs(&self, x: f64, y: &[f64], p: &[f64], f: &mut [f64]) {
        let t2 = self.tau * self.tau;
        let c = t2 * self.force(p) / (2.0 * PI);
        let h = 1.0 / (1.0 + self.kappa * x);
        let th = y[ITH] + c * g1(self.kappa, x);
        f[IZ] = th;
        f[ITH] = y[IN] + 0.5 * c * h;
        f[IN] = t2 * (0.5 * x - x * y[IP] + y[IP] * th) - c * self.kappa * h;
        f[IP] = 0.0;
        f[ID] = if x > 0.0 { th - th * th / (2.0 * x) } else { th };
    }
    fn rhs_jacobian(
        &self,
        x: f64,
        y: &[f64],
        p: &[f64],
        dfdy: &mut [f64],
        dfdp: &mut [f64],
    ) -> bool {
        let n = 5;
        let t2 = self.tau * self.tau;
        let c = t2 * self.force(p) / (2.0 * PI);
        let dc = self.dc_dp();
        let h = 1.0 / (1.0 + self.kappa * x);
        let g = g1(self.kappa, x);
        let th = y[ITH] + c * g;
        dfdy.iter_mut().for_each(|v| *v = 0.0);
        // f_Z = θ
        dfdy[IZ * n + ITH] = 1.0;
        dfdp[IZ] = g * dc;
        // f_θ̂ = N + c h/2
        dfdy[ITH * n + IN] = 1.0;
        dfdp[ITH] = 0.5 * h * dc;
        // f_N = τ²(ρ/2 − ρP + Pθ) − cκh
        dfdy[IN * n + IP] = t2 * (th - x);
        dfdy[IN * n + ITH] = t2 * y[IP];
        dfdp[IN] = (t2 * y[IP] * g - self.kappa * h) * dc;
        // f_P = 0
        dfdp[IP] = 0.0;
        // f_D = θ − θ²/(2ρ)
        let dq = if x > 0.0 { 1.0 - th / x } else { 1.0 };
        dfdy[ID * n + ITH] = dq;
        dfdp[ID] = dq * g * dc;
        true
    }
    fn bc(&self, ya: &[f64], yb: &[f64], p: &[f64], g: &mut [f64]) {
        let tau = self.tau;
        let b = self.rho_inf;
        let f = self.force(p);
        let a = f / (2.0 * PI);
        let c = tau * tau * a;
        g[0] = ya[IZ] + self.depth(p);
        g[1] = ya[ITH];
        g[2] = ya[ID];
        // Far field: v = (θ, M, ψ̃, ψ̃').
        let t = 0.5 - a / (b * b);
        let sigma = (tau * tau * t + 2.0 * tau).max(0.0).sqrt();
        let th = yb[ITH] + c * g1(self.kappa, b);
        let m = yb[IN] - c * ell(self.kappa, b);
        let psi = b * yb[IP] - 0.5 * b + a / b;
        let q = yb[IP] + yb[ID];
        let chi = q - 0.5 - a / (b * b);
        g[3] = yb[IZ] - (yb[IP] + q - 1.0);
        g[4] = (th + tau * psi + sigma * chi) / (1.0 + tau);
        g[5] = (m - tau * sigma * psi - tau * (tau * t + 1.0) * chi) / (1.0 + tau * tau);
    }
    fn singular_term(&self) -> Option<Vec<f64>> {
        let mut s = vec![0.0; 25];
        s[ITH * 5 + ITH] = -1.0;
        s[IP * 5 + ID] = 1.0;
        s[ID * 5 + ID] = -2.0;
        Some(s)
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
    pub fn new(tau: f64, nu: f64) -> Result<Self, BendingError> {
        if !(tau > 0.0 && tau.is_finite()) {
            return Err(BendingError::Tau { value: tau });
        }
        if !(nu > -1.0 && nu < 0.5) {
            return Err(BendingError::Nu { value: nu });
        }
        Ok(BendingShell {
            tau,
            nu,
            rho_inf: None,
        })
    }

    /// Use a fixed truncation radius instead of the default (see [`Self::default_rho_inf`]).
    pub fn with_rho_inf(mut self, rho_inf: f64) -> Result<Self, BendingError> {
        let min = 2.0 / self.slowest_decay_rate();
        if !(rho_inf.is_finite() && rho_inf >= min) {
            return Err(BendingError::Truncation {
                value: rho_inf,
                min,
            });
        }
        self.rho_inf = Some(rho_inf);
        Ok(self)
    }

    pub fn tau(&self) -> f64 {
        self.tau
    }
    pub fn nu(&self) -> f64 {
        self.nu
    }

    /// The scale κ = max(τ², 1) of the regularisation of the point-load singularity.
    fn kappa(&self) -> f64 {
        (self.tau * self.tau).max(1.0)
    }

    /// The slowest far-field decay rate μ: the smallest real part of the decaying roots of
    /// `λ⁴ − (τ²/2)λ² + τ² = 0`, i.e. of `λ² + σλ + τ = 0`, `σ = √(τ²/2 + 2τ)`.
    pub fn slowest_decay_rate(&self) -> f64 {
        let tau = self.tau;
        let sigma = (0.5 * tau * tau + 2.0 * tau).sqrt();
        let disc = 0.25 * sigma * sigma - tau;
        if disc > 0.0 {
            // Real roots: the slow one, written without cancellation.
            tau / (0.5 * sigma + disc.sqrt())
        } else {
            0.5 * sigma
        }
    }

    /// The default truncation radius for depth Δ (or force F ≈ πΔ): the deformed region
    /// (the mirror-buckling ridge sits at ρ = √Δ) plus 15 decay lengths 1/μ, so that the
    /// truncation error `~ exp(−2μ(ρ∞ − ρ_ridge))` is below 1e-12.
    pub fn default_rho_inf(&self, delta: f64) -> f64 {
        2.0 * delta.sqrt() + 2.0 + 15.0 / self.slowest_decay_rate()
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

    /// A graded mesh on [0, ρ∞]: geometric from h₀ (well inside the bending layer, whose
    /// width is ~1/τ in the linear regime and ~τ^(−3/2) when the membrane tension of the
    /// point load dominates), then uniform.
    fn initial_mesh(&self, rho_inf: f64) -> Vec<f64> {
        let tau = self.tau;
        let h0 = 0.02 * (1.0f64).min(1.0 / self.kappa()).min(tau.powf(-1.5));
        let hmax = (0.25 / self.slowest_decay_rate()).min(0.25);
        let mut x = vec![0.0, h0];
        loop {
            let last = x[x.len() - 1];
            let step = (0.25 * last).min(hmax);
            if last + step >= rho_inf - 0.5 * step {
                break;
            }
            x.push(last + step);
        }
        x.push(rho_inf);
        x
    }

    fn problem(&self, control: Control) -> ShellProblem {
        ShellProblem {
            tau: self.tau,
            kappa: self.kappa(),
            rho_inf: self.rho_inf_for(control),
            control,
        }
    }

    /// A guess from nothing: `Z = −Δ(1 + bρ)e^{−bρ}` with the linear stiffness.
    fn fresh_guess(&self, control: Control, problem: &ShellProblem) -> Guess {
        let k = linear_stiffness(self.tau);
        let (delta, force) = match control {
            Control::Depth(d) => (d, k * d),
            Control::Force(f) => (f / k, f),
        };
        let b = self.slowest_decay_rate().min(2.0);
        let c = self.tau * self.tau * force / (2.0 * PI);
        let kappa = self.kappa();
        let x = self.initial_mesh(problem.rho_inf);
        let p = match control {
            Control::Depth(_) => vec![force],
            Control::Force(_) => vec![delta],
        };
        Guess::from_fn(x, p, |r| {
            let e = (-b * r).exp();
            let z = -delta * (1.0 + b * r) * e;
            let th = delta * b * b * r * e;
            let m = delta * b * b * (2.0 - b * r) * e;
            let n = if r > 0.0 { m + c * ell(kappa, r) } else { m };
            vec![z, th - c * g1(kappa, r), n, 0.5, 0.0]
        })
    }

    /// A guess from a previous solution (any τ, Δ, ρ∞): its physical fields (Z, θ, M, P, Q)
    /// re-expressed in this problem's variables, with Z, θ, M and F scaled by the ratio of
    /// the prescribed quantities (a secant-free predictor).
    fn guess_from(&self, prev: &BendingSolution, control: Control, problem: &ShellProblem) -> Guess {
        let ratio = match control {
            Control::Depth(d) => d / prev.delta,
            Control::Force(f) => f / prev.force,
        };
        let force = prev.force * ratio;
        let delta = prev.delta * ratio;
        let c_new = self.tau * self.tau * force / (2.0 * PI);
        let c_old = prev.tau * prev.tau * prev.force / (2.0 * PI);
        let (k_new, k_old) = (self.kappa(), prev.kappa);
        let b = problem.rho_inf;
        let mut x: Vec<f64> = prev.raw.x.iter().copied().filter(|&r| r < b * (1.0 - 1e-9)).collect();
        let last_old = prev.raw.x[prev.raw.x.len() - 1];
        if b > last_old {
            let hmax = (0.25 / self.slowest_decay_rate()).min(0.25);
            let mut r = x[x.len() - 1];
            while r + hmax < b - 0.5 * hmax {
                r += hmax;
                x.push(r);
            }
        }
        x.push(b);
        let first_positive = x.get(1).copied().unwrap_or(b);
        let a_new = force / (2.0 * PI);
        let p = match control {
            Control::Depth(_) => vec![force],
            Control::Force(_) => vec![delta],
        };
        Guess::from_fn(x, p, |r| {
            if r > last_old {
                // The exact membrane far field.
                let rr = r.max(1e-300);
                return vec![
                    0.0,
                    -c_new * g1(k_new, r),
                    c_new * ell(k_new, rr),
                    0.5 - a_new / (rr * rr),
                    2.0 * a_new / (rr * rr),
                ];
            }
            let y = prev.raw.eval(r);
            let th = y[ITH] + c_old * g1(k_old, r);
            let rl = if r > 0.0 { r } else { first_positive };
            let m = y[IN] - c_old * ell(k_old, rl);
            vec![
                ratio * y[IZ],
                ratio * th - c_new * g1(k_new, r),
                ratio * m + c_new * ell(k_new, rl),
                y[IP],
                y[ID],
            ]
        })
    }

    fn attempt(
        &self,
        control: Control,
        guess: Option<&BendingSolution>,
        tol: f64,
    ) -> Result<BendingSolution, BendingError> {
        let problem = self.problem(control);
        let g = match guess {
            Some(prev) => self.guess_from(prev, control, &problem),
            None => self.fresh_guess(control, &problem),
        };
        let opt = Options {
            tol,
            max_nodes: 200_000,
            ..Default::default()
        };
        let sol = solve(&problem, g, &opt)?;
        let finite = sol.p.iter().chain(&sol.y).all(|v| v.is_finite());
        if !sol.converged() || !finite {
            return Err(BendingError::NotConverged {
                control: control.describe(),
                status: sol.status,
                message: sol.message.clone(),
                stats: sol.stats.clone(),
            });
        }
        let (delta, force) = match control {
            Control::Depth(d) => (d, sol.p[0]),
            Control::Force(f) => (sol.p[0], f),
        };
        if !(force > 0.0 && delta > 0.0) {
            return Err(BendingError::NotConverged {
                control: control.describe(),
                status: Status::NoConvergence,
                message: format!("converged to a non-physical branch (Delta = {delta}, F = {force})"),
                stats: sol.stats.clone(),
            });
        }
        Ok(self.finish(sol, delta, force, problem.rho_inf))
    }

    fn finish(&self, sol: Solution, delta: f64, force: f64, rho_inf: f64) -> BendingSolution {
        let kappa = self.kappa();
        let c = self.tau * self.tau * force / (2.0 * PI);
        let rho = sol.x.clone();
        let n = 5;
        let mut z = Vec::with_capacity(rho.len());
        let mut slope = Vec::with_capacity(rho.len());
        let mut psi = Vec::with_capacity(rho.len());
        let mut srr = Vec::with_capacity(rho.len());
        let mut stt = Vec::with_capacity(rho.len());
        let mut ur = Vec::with_capacity(rho.len());
        for (i, &r) in rho.iter().enumerate() {
            let y = &sol.y[i * n..(i + 1) * n];
            z.push(y[IZ]);
            slope.push(y[ITH] + c * g1(kappa, r));
            psi.push(r * y[IP]);
            srr.push(y[IP]);
            let q = y[IP] + y[ID];
            stt.push(q);
            ur.push(r * (q - self.nu * y[IP] - y[IZ]));
        }
        // Minimum hoop stress: the smallest nodal value, refined by bisection on Q' over the
        // neighbouring intervals of the C¹ cubic.
        let (imin, _) = stt
            .iter()
            .enumerate()
            .fold((0, f64::INFINITY), |(bi, bv), (i, &v)| if v < bv { (i, v) } else { (bi, bv) });
        let (mut at, mut min) = (rho[imin], stt[imin]);
        let dq = |r: f64| {
            let d = sol.interpolant.derivative(r);
            d[IP] + d[ID]
        };
        for (lo, hi) in [
            (imin.saturating_sub(1), imin),
            (imin, (imin + 1).min(rho.len() - 1)),
        ] {
            if lo == hi {
                continue;
            }
            let (mut a, mut b) = (rho[lo], rho[hi]);
            let (da, db) = (dq(a), dq(b));
            if !(da < 0.0 && db > 0.0) {
                continue;
            }
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                if dq(m) < 0.0 {
                    a = m;
                } else {
                    b = m;
                }
            }
            let r = 0.5 * (a + b);
            let y = sol.interpolant.eval(r);
            let v = y[IP] + y[ID];
            if v < min {
                min = v;
                at = r;
            }
        }
        BendingSolution {
            tau: self.tau,
            nu: self.nu,
            delta,
            force,
            rho_inf,
            rho,
            z,
            slope,
            psi,
            sigma_rr: srr,
            sigma_tt: stt,
            u_r: ur,
            min_hoop_stress: min,
            min_hoop_at: at,
            status: sol.status,
            message: sol.message.clone(),
            stats: sol.stats.clone(),
            raw: sol,
            kappa,
        }
    }

    fn check_tol(tol: f64) -> Result<(), BendingError> {
        if !(tol.is_finite() && (1e-12..=1e-2).contains(&tol)) {
            return Err(BendingError::Tolerance { value: tol });
        }
        Ok(())
    }

    /// Solve with a prescribed quantity, by continuation where a direct solve fails: from
    /// the guess's value (or from a small value when there is no guess) towards the target
    /// in geometric steps, halving a step that fails.
    fn solve_controlled(
        &self,
        target: Control,
        guess: Option<&BendingSolution>,
        tol: f64,
    ) -> Result<BendingSolution, BendingError> {
        let first = self.attempt(target, guess, tol);
        let first_err = match first {
            Ok(s) => return Ok(s),
            Err(e @ BendingError::NotConverged { .. }) => e,
            Err(e) => return Err(e),
        };
        let value = |c: Control| match c {
            Control::Depth(d) => d,
            Control::Force(f) => f,
        };
        let make = |v: f64| match target {
            Control::Depth(_) => Control::Depth(v),
            Control::Force(_) => Control::Force(v),
        };
        let goal = value(target);
        // Starting point of the ladder.
        let (mut current, mut cur_val) = match guess {
            Some(g) if g.tau == self.tau => {
                let v = match target {
                    Control::Depth(_) => g.delta,
                    Control::Force(_) => g.force,
                };
                (g.clone(), v)
            }
            _ => {
                let mut v0 = goal.min(match target {
                    Control::Depth(_) => 0.05,
                    Control::Force(_) => 0.05 * linear_stiffness(self.tau),
                });
                let mut start = None;
                for _ in 0..6 {
                    match self.attempt(make(v0), None, tol) {
                        Ok(s) => {
                            start = Some(s);
                            break;
                        }
                        Err(BendingError::NotConverged { .. }) => v0 *= 0.1,
                        Err(e) => return Err(e),
                    }
                }
                match start {
                    Some(s) => (s, v0),
                    None => return Err(first_err),
                }
            }
        };
        let mut factor: f64 = 1.5;
        let mut failures = 0;
        while (cur_val / goal - 1.0).abs() > 1e-14 {
            let next = if goal > cur_val {
                (cur_val * factor).min(goal)
            } else {
                (cur_val / factor).max(goal)
            };
            match self.attempt(make(next), Some(&current), tol) {
                Ok(s) => {
                    current = s;
                    cur_val = next;
                    factor = (factor * 1.3).min(2.0);
                }
                Err(BendingError::NotConverged { .. }) if failures < 12 => {
                    failures += 1;
                    factor = factor.sqrt();
                }
                Err(e) => return Err(e),
            }
        }
        // The last step solved the target itself; return that solution.
        Ok(current)
    }

    /// Solve at prescribed depth Δ > 0 (SI eqs. (fvk1:p>0), (fvk2:p>0)); the unknown is F.
    ///
    /// `guess`: a previous solution (any Δ, same or other τ) for continuation. `tol`: the
    /// solver's RMS residual tolerance, in [1e-12, 1e-2] (1e-6 gives F to ~1e-7).
    pub fn solve_depth(
        &self,
        delta: f64,
        guess: Option<&BendingSolution>,
        tol: f64,
    ) -> Result<BendingSolution, BendingError> {
        if !(delta > 0.0 && delta.is_finite()) {
            return Err(BendingError::Depth { value: delta });
        }
        Self::check_tol(tol)?;
        self.solve_controlled(Control::Depth(delta), guess, tol)
    }

    /// Solve at prescribed force F > 0; the unknown is Δ.
    pub fn solve_force(
        &self,
        force: f64,
        guess: Option<&BendingSolution>,
        tol: f64,
    ) -> Result<BendingSolution, BendingError> {
        if !(force > 0.0 && force.is_finite()) {
            return Err(BendingError::Force { value: force });
        }
        Self::check_tol(tol)?;
        self.solve_controlled(Control::Force(force), guess, tol)
    }

    /// Solutions at each depth of `deltas` (in the given order), each from the previous one
    /// by continuation. Stops at the first failure, which is returned with the solutions so far.
    pub fn sweep_depth(
        &self,
        deltas: &[f64],
        tol: f64,
    ) -> (Vec<BendingSolution>, Option<BendingError>) {
        let mut out: Vec<BendingSolution> = Vec::with_capacity(deltas.len());
        for &d in deltas {
            match self.solve_depth(d, out.last(), tol) {
                Ok(s) => out.push(s),
                Err(e) => return (out, Some(e)),
            }
        }
        (out, None)
    }
}

#[cfg(test)]
mod tests;
