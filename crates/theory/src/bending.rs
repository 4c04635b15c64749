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
//! displacement `u_r = ρ(Q − νP − Z)` (SI eq. (Utensile)) then vanishes at 0 for every ν,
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
}

/// `φ(ρ) = (1 − e^{−ρ²})/ρ²`: 1/ρ² up to exponentially small terms, 1 at ρ = 0.
fn phi(rho: f64) -> f64 {
    let u = rho * rho;
    if u < 1e-300 {
        1.0
    } else {
        -(-u).exp_m1() / u
    }
}

/// `β = dφ/d(ln ρ) = 2e^{−u} − 2(1 − e^{−u})/u`, u = ρ².
fn beta(rho: f64) -> f64 {
    let u = rho * rho;
    if u < 1e-4 {
        -u + 2.0 * u * u / 3.0 - u * u * u / 4.0
    } else {
        2.0 * (-u).exp() + 2.0 * (-u).exp_m1() / u
    }
}

/// σ_rr = P = 1/2 − aφ + p̃ and D = Q − P = d̃ − aβ from the solver's variables, a = F/2π.
fn stresses(force: f64, rho: f64, pt: f64, dt: f64) -> (f64, f64) {
    let a = force / (2.0 * PI);
    (0.5 - a * phi(rho) + pt, dt - a * beta(rho))
}

/// Above this τ a solve without a guess continues in τ from here.
const TAU_DIRECT: f64 = 300.0;

/// Largest mesh of one solve.
const MAX_NODES: usize = 50_000;

/// The boundary-value problem in `s = ln ρ` on `[ln ρ₀, ln ρ∞]`; `y = (Z, θ, M, p̃, d̃)`.
struct ShellProblem {
    tau: f64,
    /// ln ρ₀.
    s0: f64,
    rho_inf: f64,
    control: Control,
}

const IZ: usize = 0;
const ITH: usize = 1;
const IM: usize = 2;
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
    /// dF/dp: 1 when the parameter is F, 0 when it is Δ.
    fn df_dp(&self) -> f64 {
        match self.control {
            Control::Depth(_) => 1.0,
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
    fn rhs(&self, s: f64, y: &[f64], p: &[f64], f: &mut [f64]) {
        let t2 = self.tau * self.tau;
        let a = self.force(p) / (2.0 * PI);
        let r = s.exp();
        let u = r * r;
        let e = (-u).exp();
        let th = y[ITH];
        let pp = 0.5 - a * phi(r) + y[IP];
        f[IZ] = r * th;
        f[ITH] = r * y[IM] - th;
        f[IM] = -t2 * a * e - t2 * u * y[IP] + t2 * r * pp * th;
        f[IP] = y[ID];
        f[ID] = r * th - 0.5 * th * th - 2.0 * y[ID] - 4.0 * a * u * e;
    }
    fn rhs_jacobian(
        &self,
        s: f64,
        y: &[f64],
        p: &[f64],
        dfdy: &mut [f64],
        dfdp: &mut [f64],
    ) -> bool {
        let n = 5;
        let t2 = self.tau * self.tau;
        let a = self.force(p) / (2.0 * PI);
        let r = s.exp();
        let u = r * r;
        let e = (-u).exp();
        let th = y[ITH];
        let ph = phi(r);
        let pp = 0.5 - a * ph + y[IP];
        let da = self.df_dp() / (2.0 * PI);
        dfdy.iter_mut().for_each(|v| *v = 0.0);
        dfdp.iter_mut().for_each(|v| *v = 0.0);
        dfdy[IZ * n + ITH] = r;
        dfdy[ITH * n + IM] = r;
        dfdy[ITH * n + ITH] = -1.0;
        dfdy[IM * n + IP] = t2 * (r * th - u);
        dfdy[IM * n + ITH] = t2 * r * pp;
        dfdp[IM] = (-t2 * e - t2 * r * th * ph) * da;
        dfdy[IP * n + ID] = 1.0;
        dfdy[ID * n + ITH] = r - th;
        dfdy[ID * n + ID] = -2.0;
        dfdp[ID] = -4.0 * u * e * da;
        true
    }
    fn bc(&self, ya: &[f64], yb: &[f64], p: &[f64], g: &mut [f64]) {
        let tau = self.tau;
        let f = self.force(p);
        let a = f / (2.0 * PI);
        let c = tau * tau * a;
        // Core: the plate expansion M = −c ln ρ + M₀, θ = ρ(M + c/2)/2,
        // Z = −Δ + ρ²(M + c)/4, D = ρθ/4 + cρ²/32 (errors O(τ²ρ₀²(1 + P)) relative),
        // with D = d̃ − aβ(ρ₀).
        let r0 = self.s0.exp();
        g[0] = ya[IZ] + self.depth(p) - 0.25 * r0 * r0 * (ya[IM] + c);
        g[1] = ya[ITH] - 0.5 * r0 * (ya[IM] + 0.5 * c);
        g[2] = ya[ID] - a * beta(r0) - 0.25 * r0 * ya[ITH] - c * r0 * r0 / 32.0;
        // Far field: v = (θ, M, ψ̃, ψ̃'), ψ̃ = ρp̃ + a e^{−ρ²}/ρ,
        // ψ̃' = p̃ + d̃ − a e^{−ρ²}(2 + 1/ρ²), and ψ̃' + ψ̃/ρ = 2p̃ + d̃ − 2a e^{−ρ²}.
        let b = self.rho_inf;
        let u = b * b;
        let e = (-u).exp();
        let t = 0.5 - a / u;
        let sigma = (tau * tau * t + 2.0 * tau).max(0.0).sqrt();
        let psi = b * yb[IP] + a * e / b;
        let chi = yb[IP] + yb[ID] - a * e * (2.0 + 1.0 / u);
        g[3] = yb[IZ] - (2.0 * yb[IP] + yb[ID] - 2.0 * a * e);
        g[4] = (yb[ITH] + tau * psi + sigma * chi) / (1.0 + tau);
        g[5] = (yb[IM] - tau * sigma * psi - tau * (tau * t + 1.0) * chi) / (1.0 + tau * tau);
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

    /// The core radius ρ₀ = 1e-8 min(1, τ^(−3/2)), far inside the bending layer (width ~1/τ
    /// in the linear regime, ~τ^(−3/2) where the point load's own membrane tension
    /// dominates), so that the neglected terms O(τ²ρ₀²(1 + P)) of the core expansion are
    /// below rounding.
    fn core_radius(&self) -> f64 {
        1e-8 * self.tau.powf(-1.5).min(1.0)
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

    /// The initial mesh in s = ln ρ: geometric in ρ (steps of 0.25 in s) from ρ₀ until the
    /// step in ρ reaches `hmax`, then uniform in ρ up to ρ∞.
    fn initial_mesh(&self, rho_inf: f64) -> Vec<f64> {
        let hmax = (0.25 / self.slowest_decay_rate()).min(0.25);
        let mut s = vec![self.core_radius().ln()];
        loop {
            let last = s[s.len() - 1].exp();
            let step = (last * (0.25f64.exp() - 1.0)).min(hmax);
            if last + step >= rho_inf - 0.5 * step {
                break;
            }
            s.push((last + step).ln());
        }
        s.push(rho_inf.ln());
        s
    }

    fn problem(&self, control: Control) -> ShellProblem {
        ShellProblem {
            tau: self.tau,
            s0: self.core_radius().ln(),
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
        let x = self.initial_mesh(problem.rho_inf);
        let p = match control {
            Control::Depth(_) => vec![force],
            Control::Force(_) => vec![delta],
        };
        Guess::from_fn(x, p, |s| {
            let r = s.exp();
            let e = (-b * r).exp();
            let z = -delta * (1.0 + b * r) * e;
            let th = delta * b * b * r * e;
            let m = delta * b * b * (2.0 - b * r) * e;
            vec![z, th, m, 0.0, 0.0]
        })
    }

    /// A guess from a previous solution (any τ, Δ, ρ∞): its fields, with Z, θ, M and F
    /// scaled by the ratio of the prescribed quantities; outside its interval, the nearest
    /// end's values (core) or the exact membrane far field.
    fn guess_from(
        &self,
        prev: &BendingSolution,
        control: Control,
        problem: &ShellProblem,
    ) -> Guess {
        let ratio = match control {
            Control::Depth(d) => d / prev.delta,
            Control::Force(f) => f / prev.force,
        };
        let force = prev.force * ratio;
        let delta = prev.delta * ratio;
        let (pa, pb) = prev.raw.interpolant.domain();
        // A fresh initial mesh, not the previous (refined) one: refinement only adds nodes,
        // and features that move with Δ would otherwise accumulate them.
        let x = self.initial_mesh(problem.rho_inf);
        let p = match control {
            Control::Depth(_) => vec![force],
            Control::Force(_) => vec![delta],
        };
        Guess::from_fn(x, p, |s| {
            if s > pb {
                // The exact membrane far field: all deviation variables vanish.
                return vec![0.0; 5];
            }
            let y = prev.raw.eval(s.max(pa));
            vec![ratio * y[IZ], ratio * y[ITH], ratio * y[IM], y[IP], y[ID]]
        })
    }

    fn attempt(
        &self,
        control: Control,
        guess: Option<&BendingSolution>,
        tol: f64,
        max_nodes: usize,
    ) -> Result<BendingSolution, BendingError> {
        let problem = self.problem(control);
        let g = match guess {
            Some(prev) => self.guess_from(prev, control, &problem),
            None => self.fresh_guess(control, &problem),
        };
        let opt = Options {
            tol,
            max_nodes,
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
                message: format!(
                    "converged to a non-physical branch (Delta = {delta}, F = {force})"
                ),
                stats: sol.stats.clone(),
            });
        }
        Ok(self.finish(sol, delta, force, problem.rho_inf))
    }

    fn finish(&self, sol: Solution, delta: f64, force: f64, rho_inf: f64) -> BendingSolution {
        let n = 5;
        let m = sol.x.len() + 1;
        let mut rho = Vec::with_capacity(m);
        let mut z = Vec::with_capacity(m);
        let mut slope = Vec::with_capacity(m);
        let mut psi = Vec::with_capacity(m);
        let mut srr = Vec::with_capacity(m);
        let mut stt = Vec::with_capacity(m);
        let mut ur = Vec::with_capacity(m);
        // ρ = 0: the limits (Z = −Δ, Z' = 0, σ_rr = σ_θθ = P(0) ≈ P(ρ₀), u_r = 0).
        rho.push(0.0);
        z.push(-delta);
        slope.push(0.0);
        psi.push(0.0);
        let (p0, _) = stresses(force, sol.x[0].exp(), sol.y[IP], sol.y[ID]);
        srr.push(p0);
        stt.push(p0);
        ur.push(0.0);
        for (i, &s) in sol.x.iter().enumerate() {
            let r = s.exp();
            let y = &sol.y[i * n..(i + 1) * n];
            let (pp, dd) = stresses(force, r, y[IP], y[ID]);
            let q = pp + dd;
            rho.push(r);
            z.push(y[IZ]);
            slope.push(y[ITH]);
            psi.push(r * pp);
            srr.push(pp);
            stt.push(q);
            ur.push(r * (q - self.nu * pp - y[IZ]));
        }
        // Minimum hoop stress: the smallest nodal value, refined by bisection on dQ/ds over
        // the neighbouring intervals of the C¹ cubic.
        let (imin, _) =
            stt.iter()
                .enumerate()
                .skip(1)
                .fold(
                    (1, f64::INFINITY),
                    |(bi, bv), (i, &v)| if v < bv { (i, v) } else { (bi, bv) },
                );
        let (mut at, mut min) = (rho[imin], stt[imin]);
        let k = imin - 1; // index in sol.x
                          // dQ/ds = dp̃/ds + dd̃/ds − a d(φ + β)/ds.
        let a = force / (2.0 * PI);
        let dq = |s: f64| {
            let d = sol.interpolant.derivative(s);
            let r = s.exp();
            let hh = 1e-6;
            let fb = |x: f64| phi(x) + beta(x);
            let dfb = (fb(r * (1.0 + hh)) - fb(r * (1.0 - hh))) / (2.0 * hh);
            d[IP] + d[ID] - a * dfb
        };
        let last = sol.x.len() - 1;
        for (lo, hi) in [(k.saturating_sub(1), k), (k, (k + 1).min(last))] {
            if lo == hi {
                continue;
            }
            let (mut a, mut b) = (sol.x[lo], sol.x[hi]);
            if !(dq(a) < 0.0 && dq(b) > 0.0) {
                continue;
            }
            for _ in 0..60 {
                let mid = 0.5 * (a + b);
                if dq(mid) < 0.0 {
                    a = mid;
                } else {
                    b = mid;
                }
            }
            let sm = 0.5 * (a + b);
            let y = sol.interpolant.eval(sm);
            let (pp, dd) = stresses(force, sm.exp(), y[IP], y[ID]);
            let v = pp + dd;
            if v < min {
                min = v;
                at = sm.exp();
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
        // Without a guess, a large τ is reached by continuation in τ from TAU_DIRECT
        // (factors of 3): a fresh guess has no bending layer and costs many more rounds.
        if guess.is_none() && self.tau > TAU_DIRECT {
            let mut t = TAU_DIRECT;
            let mut g: Option<BendingSolution> = None;
            while t < self.tau {
                let sh = BendingShell {
                    tau: t,
                    ..self.clone()
                };
                g = Some(sh.solve_controlled(target, g.as_ref(), tol)?);
                t *= 3.0;
            }
            return self.solve_controlled(target, g.as_ref(), tol);
        }
        let first = self.attempt(target, guess, tol, MAX_NODES);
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
                    match self.attempt(make(v0), None, tol, MAX_NODES) {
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
        let mut factor: f64 = 1.25;
        let mut failures = 0;
        while (cur_val / goal - 1.0).abs() > 1e-14 {
            let next = if goal > cur_val {
                (cur_val * factor).min(goal)
            } else {
                (cur_val / factor).max(goal)
            };
            // A failing step is abandoned early: a converged neighbour needs about as many
            // nodes as the current solution.
            let budget = (10 * current.stats.nodes).clamp(5_000, MAX_NODES);
            match self.attempt(make(next), Some(&current), tol, budget) {
                Ok(s) => {
                    current = s;
                    cur_val = next;
                    factor = (factor * 1.2).min(1.25);
                    failures = 0;
                }
                Err(BendingError::NotConverged { .. }) if failures < 10 => {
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
    /// `guess`: a previous solution (any Δ, same or other τ) for continuation; without one,
    /// or when the direct solve fails, the depth is reached by a continuation ladder (and a
    /// large τ by continuation in τ). `tol`: the solver's RMS residual tolerance, in
    /// [1e-12, 1e-2]. Measured at τ = 52.5, Δ = 4: F = 6.4941189957 (tol 1e-5),
    /// 6.4941190375 (1e-6), 6.4941190405 (1e-8), 6.4941190405 (1e-9); at τ ≳ 1000 a tol
    /// below 1e-6 costs many refinement rounds (the far field is stiff there, rates ~τ/√2).
    /// At small Δ the residual control is effectively absolute, so the relative error of F
    /// grows like tol/Δ (Δ = 1e-4 needs tol ≈ 1e-10 for F/Δ to 1e-8).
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

    /// The onset of hoop compression: the depth Δ_c at which min σ_θθ first reaches 0, and
    /// where (ρ_c). Bracketed by continuation from Δ = 1 in steps of 10%, then found by
    /// the Illinois variant of regula falsi on min σ_θθ(Δ) to |min σ_θθ| < 1e-10.
    /// (The membrane values, τ → ∞, are Δ_c ≈ 2.52, r_c ≈ 0.57 ℓ_p.)
    pub fn compression_onset(&self, tol: f64) -> Result<BendingSolution, BendingError> {
        Self::check_tol(tol)?;
        let mut lo = self.solve_depth(1.0, None, tol)?;
        if lo.min_hoop_stress <= 0.0 {
            return Err(BendingError::NotConverged {
                control: "compression onset".into(),
                status: Status::NoConvergence,
                message: format!(
                    "the hoop stress is already compressive at Delta = 1 (min {})",
                    lo.min_hoop_stress
                ),
                stats: lo.stats.clone(),
            });
        }
        let mut hi = loop {
            let next = self.solve_depth(lo.delta * 1.1, Some(&lo), tol)?;
            if next.min_hoop_stress <= 0.0 {
                break next;
            }
            if next.delta > 1e3 {
                return Err(BendingError::NotConverged {
                    control: "compression onset".into(),
                    status: Status::NoConvergence,
                    message: "no compressive hoop stress up to Delta = 1000".into(),
                    stats: next.stats.clone(),
                });
            }
            lo = next;
        };
        let (mut glo, mut ghi) = (lo.min_hoop_stress, hi.min_hoop_stress);
        let mut side = 0i32;
        for _ in 0..60 {
            let d = (lo.delta * ghi - hi.delta * glo) / (ghi - glo);
            let mid = self.solve_depth(d, Some(&lo), tol)?;
            let g = mid.min_hoop_stress;
            if g.abs() < 1e-10 || (hi.delta - lo.delta) < 1e-12 * d {
                return Ok(mid);
            }
            if g > 0.0 {
                lo = mid;
                glo = g;
                if side == 1 {
                    ghi *= 0.5;
                }
                side = 1;
            } else {
                hi = mid;
                ghi = g;
                if side == -1 {
                    glo *= 0.5;
                }
                side = -1;
            }
        }
        Ok(if glo.abs() < ghi.abs() { lo } else { hi })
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
