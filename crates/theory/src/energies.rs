//! Energies of a solved wrinkled shell (main text section "The energy stored in the
//! indented shell", SI section "The sub-dominant energy"), and the wrinkle number.
//!
//! Energies are in units of `p ℓ_p⁴/R` (which is `p R δ²` at Δ = 1; see [`crate::scales`]).
//!
//! - **Gas work** (main text eq. (19) [FTUgas]): `U_gas = p ΔV = 2π p ∫ r |ζ̄| dr`, dimensionless
//!   `2π ∫ ρ (−Z) dρ` over the whole shell.
//! - **Stretching** of the mean state: the change of the elastic energy
//!   `π ∫ ρ (σ_rr ε_rr + σ_θθ ε_θθ) dρ` from the inflated state (σ = ½ isotropic, in units of
//!   pR, strains in units of pR/Y): in the tensile regions `σ_rr² + σ_θθ² − 2νσ_rrσ_θθ`, in the
//!   annulus `σ_rr ε_rr = (C/ρ)²`, minus the uniform state's `(1 − ν)/2`. The difference decays
//!   like ρ⁻⁴ in the far field (`Ψ = ρ/2 − F/(2πρ)` there), so the integral converges.
//!   The paper's estimate (eq. (15) [FTUelast]) counts the annulus only, `π C² ln(L_O/L_I)`; both are
//!   returned.
//! - **Slaving** (main text eq. (16) [FTslaving]; SI eqs. (72) [uslave] and (74) [Slaving], derived here in the
//!   dimensionless variables): the hoop strain of the mean state is taken up by the wrinkles,
//!   `(m²/4) f̃²/ρ² = −νC/ρ − Z − U_r/ρ` with `U_r` integrated across the annulus from its value
//!   `−νC − L_O Z(L_O)` at `L_O`; hence
//!   `m² f̃² = 4ρ [C ln(L_O/ρ) + ∫_ρ^{L_O} (ρZ' − Z'²/2) dρ]`, which vanishes at `L_O` and, by the
//!   closure condition, at `L_I`.
//! - **Sub-dominant energies** (SI eqs. (85) [Ustretch2] and the bending energy): with
//!   `f̃² = A(ρ)/m²`, `A = m² f̃²`,
//!   `U_s = (π/2) ∫ f̃² (1 − Z'')² ρ dρ = S/m²` (the term the SI keeps, eq. (86) [UstretchFinal];
//!   in the annulus `1 − Z'' = ρ/C`) and `U_b = (π/(2τ²)) m⁴ ∫ f̃²/ρ³ dρ = m² B` (from
//!   `∇²ζ ≈ −m² f/r²` and `B/(pRℓ_p²) = τ⁻²`). Their sum is least at `m* = (S/B)^{1/4}`.
//!   The SI's other stretching term `¼ f̃'² C/ρ` is left out as the SI does: it is
//!   sub-dominant at large Δ, and with the square-root zeros of the tension-field amplitude at
//!   `L_I` and `L_O` it diverges logarithmically there (bending regularizes those edges).

use crate::quadrature::gauss_legendre;
use crate::tension_field::TensionFieldSolution;
use crate::TheoryError;
use serde::Serialize;
use std::f64::consts::PI;

/// Energies and the wrinkle number of a wrinkled state.
#[derive(Debug, Clone, Serialize)]
pub struct Energies {
    pub delta: f64,
    pub tau: f64,
    /// U_gas in units of p ℓ_p⁴/R.
    pub gas: f64,
    /// U_gas/(p R δ²) = U_gas/Δ² (→ 0.995 as Δ → ∞).
    pub gas_over_delta_squared: f64,
    /// The change of the stretching energy of the mean state, the whole shell.
    pub strain: f64,
    /// The paper's annulus estimate π C² ln(L_O/L_I).
    pub strain_annulus: f64,
    /// The coefficient S of U_s = S/m².
    pub stretch_coefficient: f64,
    /// The coefficient B of U_b = B m².
    pub bend_coefficient: f64,
    /// The wrinkle number m* = (S/B)^{1/4} that minimises U_s + U_b.
    pub wrinkle_number: f64,
    /// U_s and U_b at m*.
    pub stretch_at_optimum: f64,
    pub bend_at_optimum: f64,
    /// m* / [τ^{1/2} (Δ²/ln Δ)^{1/4}], the prefactor of main text eq. (17) [scaling-m].
    pub scaling_prefactor: f64,
}

/// `A(ρ) = m² f̃²` in the annulus of a solution (the slaving condition).
pub fn slaving(s: &TensionFieldSolution, rho: f64) -> f64 {
    let a = crate::tension_field::Annulus {
        force: s.force,
        c: s.c,
    };
    // ∫_ρ^{L_O} (ρZ' − Z'²/2) = −(P(L_O) − P(ρ)) with P the closure primitive.
    4.0 * rho
        * (s.c * (s.l_outer / rho).ln()
            - (a.closure_primitive(s.l_outer) - a.closure_primitive(rho)))
}

/// Energies of `s` for the dimensionless pressure τ and Poisson's ratio ν.
pub fn energies(s: &TensionFieldSolution, tau: f64, nu: f64) -> Result<Energies, TheoryError> {
    crate::model::check_positive("τ", tau)?;
    crate::model::check_poisson(nu)?;
    let (li, lo) = (s.l_inner, s.l_outer);
    // Gas work over the three regions.
    let pieces = 64;
    let core = gauss_legendre(|r| -r * s.mean_shape(r), 0.0, li, pieces, true);
    let annulus = gauss_legendre(|r| -r * s.mean_shape(r), li, lo, pieces, false);
    let outer = gauss_legendre(|r| -r * s.mean_shape(r), lo, s.rho_inf, 4 * pieces, false);
    let gas = 2.0 * PI * (core + annulus + outer);
    // Stretching energy of the mean state, relative to the inflated shell.
    let uniform = 0.5 * (1.0 - nu);
    let tensile = |r: f64| {
        let [_, _, _, srr, sqq] = s.state(r);
        r * (srr * srr + sqq * sqq - 2.0 * nu * srr * sqq - uniform)
    };
    let strain = PI
        * (gauss_legendre(tensile, 0.0, li, pieces, true)
            + gauss_legendre(|r| r * ((s.c / r).powi(2) - uniform), li, lo, pieces, false)
            + gauss_legendre(tensile, lo, s.rho_inf, 4 * pieces, false)
            // Beyond ρ_∞: Ψ = ρ/2 − F/(2πρ), the excess is 2(1+ν)(F/2π)² ρ⁻⁴.
            + 2.0 * (1.0 + nu) * (s.force / (2.0 * PI)).powi(2) / (2.0 * s.rho_inf.powi(2)));
    let strain_annulus = PI * s.c * s.c * (lo / li).ln();
    // Sub-dominant energies.
    let stretch = 0.5 * PI / (s.c * s.c)
        * gauss_legendre(|r| slaving(s, r) * r.powi(3), li, lo, pieces, false);
    let bend = 0.5 * PI / (tau * tau)
        * gauss_legendre(|r| slaving(s, r) / r.powi(3), li, lo, pieces, false);
    let m = (stretch / bend).powf(0.25);
    let d = s.delta;
    Ok(Energies {
        delta: d,
        tau,
        gas,
        gas_over_delta_squared: gas / (d * d),
        strain,
        strain_annulus,
        stretch_coefficient: stretch,
        bend_coefficient: bend,
        wrinkle_number: m,
        stretch_at_optimum: stretch / (m * m),
        bend_at_optimum: bend * m * m,
        scaling_prefactor: m / (tau.sqrt() * (d * d / d.ln()).powf(0.25)),
    })
}
