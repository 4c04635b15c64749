//! The equations of the shell with bending as they are solved: the first-order system in
//! `s = ln ρ` with the stresses carried as deviations from the membrane far field, the core
//! (plate) conditions at ρ₀ and the far-field conditions at ρ∞, all derived in the
//! documentation of [`super`] from SI eqs. (2) [fvk1:p>0] and (3) [fvk2:p>0] (SI section "Governing
//! equations", its second and third displayed equations).

use crate::model::Control;
use shellindent_bvp::BvpProblem;
use std::f64::consts::PI;

/// The core radius ρ₀ = 1e-8 min(1, τ^(−3/2)) (see [`super::BendingShell`]).
pub(crate) fn core_radius(tau: f64) -> f64 {
    1e-8 * tau.powf(-1.5).min(1.0)
}

/// The slowest far-field decay rate μ: the smallest real part of the decaying roots of
/// `λ⁴ − (τ²/2)λ² + τ² = 0`, i.e. of `λ² + σλ + τ = 0`, `σ = √(τ²/2 + 2τ)`.
pub(crate) fn slowest_decay_rate(tau: f64) -> f64 {
    let sigma = (0.5 * tau * tau + 2.0 * tau).sqrt();
    let disc = 0.25 * sigma * sigma - tau;
    if disc > 0.0 {
        // Real roots: the slow one, written without cancellation.
        tau / (0.5 * sigma + disc.sqrt())
    } else {
        0.5 * sigma
    }
}

/// The default truncation radius for depth Δ: the deformed region (the mirror-buckling
/// ridge sits at ρ = √Δ) plus 15 decay lengths 1/μ.
pub(crate) fn default_rho_inf(tau: f64, delta: f64) -> f64 {
    2.0 * delta.sqrt() + 2.0 + 15.0 / slowest_decay_rate(tau)
}

/// `φ(ρ) = (1 − e^{−ρ²})/ρ²`: 1/ρ² up to exponentially small terms, 1 at ρ = 0.
pub(crate) fn phi(rho: f64) -> f64 {
    let u = rho * rho;
    if u < 1e-300 {
        1.0
    } else {
        -(-u).exp_m1() / u
    }
}

/// `β = dφ/d(ln ρ) = 2e^{−u} − 2(1 − e^{−u})/u`, u = ρ².
pub(crate) fn beta(rho: f64) -> f64 {
    let u = rho * rho;
    if u < 1e-4 {
        -u + 2.0 * u * u / 3.0 - u * u * u / 4.0
    } else {
        2.0 * (-u).exp() + 2.0 * (-u).exp_m1() / u
    }
}

/// σ_rr = P = 1/2 − aφ + p̃ and D = Q − P = d̃ − aβ from the solver's variables, a = F/2π.
pub(crate) fn stresses(force: f64, rho: f64, pt: f64, dt: f64) -> (f64, f64) {
    let a = force / (2.0 * PI);
    (0.5 - a * phi(rho) + pt, dt - a * beta(rho))
}

/// The boundary-value problem in `s = ln ρ` on `[ln ρ₀, ln ρ∞]`; `y = (Z, θ, M, p̃, d̃)`.
pub(crate) struct ShellProblem {
    pub(crate) tau: f64,
    /// ln ρ₀.
    pub(crate) s0: f64,
    pub(crate) rho_inf: f64,
    pub(crate) control: Control,
    /// The unit of the moment variable: the solver's third unknown is `M / m_scale`
    /// (1 for the bending model; τ² for the stability base states, see [`moment_scale`]).
    pub(crate) m_scale: f64,
}

/// The moment unit that keeps the residual of the moment equation above round-off at
/// large τ: with `M̂ = M/τ²`, SI (fvk1:p>0) reads `dM̂/ds = −a e^{−ρ²} − ρ²p̃ + ρPθ`, whose
/// terms are O(1), instead of `dM/ds` = τ² times them. Outside the boundary layers those
/// terms cancel to O(1) in `dM/ds`, so their rounding error, ~1e-16 τ², is a floor on the
/// relative residual of the unscaled equation: 1e-8 at τ = 10⁴, above the base-state
/// tolerance, and refinement on that noise drives the mesh to 60 000 nodes (intervals of
/// 5e-9 at ρ = 1.23, τ = 10⁴, Δ = 2.54). In the scaled form a defect δ of the moment
/// equation moves the slaved slope θ ≈ (a e^{−ρ²} + ρ²p̃)/(ρP) by δ/(ρP), the accuracy
/// wanted; in the layers dM̂/ds = O(1) and the control is that of the unscaled form.
pub(crate) fn moment_scale(tau: f64) -> f64 {
    tau * tau
}

pub(crate) const IZ: usize = 0;
pub(crate) const ITH: usize = 1;
pub(crate) const IM: usize = 2;
pub(crate) const IP: usize = 3;
pub(crate) const ID: usize = 4;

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
        let ms = self.m_scale;
        let t2 = t2 / ms;
        f[IZ] = r * th;
        f[ITH] = r * ms * y[IM] - th;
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
        let ms = self.m_scale;
        let t2 = t2 / ms;
        dfdy.iter_mut().for_each(|v| *v = 0.0);
        dfdp.iter_mut().for_each(|v| *v = 0.0);
        dfdy[IZ * n + ITH] = r;
        dfdy[ITH * n + IM] = r * ms;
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
        let (ma, mb) = (self.m_scale * ya[IM], self.m_scale * yb[IM]);
        g[0] = ya[IZ] + self.depth(p) - 0.25 * r0 * r0 * (ma + c);
        g[1] = ya[ITH] - 0.5 * r0 * (ma + 0.5 * c);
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
        g[5] = (mb - tau * sigma * psi - tau * (tau * t + 1.0) * chi) / (1.0 + tau * tau);
    }
}
