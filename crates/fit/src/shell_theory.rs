//! The one place where this crate calls `shellindent-theory`: dimensionless force curves of
//! the three models, the onsets and the constants. Everything else in the crate sees plain
//! numbers, so a change of the theory crate's interface is absorbed here.
//!
//! Dimensionless variables as in the SI (eq. ndim:p>0): Δ = δ R/ℓ_p², F = f/(p ℓ_p²),
//! τ = p R²/√(Y B), ℓ_p = (p R³/Y)^{1/2}, Y = E t, B = E t³/[12(1 − ν²)].

use shellindent_theory::asymptotics::Constants;
use shellindent_theory::bending::{linear_stiffness as bending_linear_stiffness, BendingShell};
use shellindent_theory::membrane::MembraneShell;
use shellindent_theory::model::{Model, ModelSolution};
use shellindent_theory::tension_field::{onset_depth, TensionField};

/// A failure of the theory, as text (the fit reports it and stops).
#[derive(Debug, Clone, thiserror::Error)]
#[error("{0}")]
pub struct TheoryFailure(pub String);

fn fail(e: impl std::fmt::Display) -> TheoryFailure {
    TheoryFailure(e.to_string())
}

/// Solver tolerance of the tabulated solves (relative RMS residual of the collocation).
const TOL: f64 = 1e-7;

/// The linear stiffness F/Δ as Δ → 0 of the shell with bending (`π s/artanh s`,
/// `s = √(1 − 16/τ²)`; bending module doc).
pub fn linear_stiffness(tau: f64) -> f64 {
    bending_linear_stiffness(tau)
}

/// lim F/Δ of the wrinkled shell, 1.99… (main text eq. FTforcelaw).
pub fn isometry_stiffness() -> f64 {
    static K: std::sync::OnceLock<f64> = std::sync::OnceLock::new();
    *K.get_or_init(|| Constants::compute().stiffness)
}

/// Δ_c of the membrane shell (hoop stress first compressive), 2.5196….
pub fn membrane_onset() -> Result<f64, TheoryFailure> {
    onset_depth().map_err(fail)
}

/// Δ at which the hoop stress of the shell with bending first turns compressive.
pub fn bending_hoop_onset(tau: f64) -> Result<f64, TheoryFailure> {
    let shell = BendingShell::new(tau, 0.3)
        .and_then(|s| s.with_tol(1e-8))
        .map_err(fail)?;
    shell.onset(1e-10).map(|o| o.delta_c).map_err(fail)
}

/// F(Δ) of the axisymmetric shell with bending at τ, for increasing `deltas`, by
/// continuation. (ν does not enter F(Δ): bending module doc, "Core".)
pub fn bending_forces(tau: f64, deltas: &[f64]) -> Result<Vec<f64>, TheoryFailure> {
    let shell = BendingShell::new(tau, 0.3)
        .and_then(|s| s.with_tol(TOL))
        .map_err(fail)?;
    let sols = shell.sweep(deltas).into_result().map_err(fail)?;
    Ok(sols.iter().map(|s| s.force()).collect())
}

/// F(Δ) of the axisymmetric membrane shell (τ = ∞), increasing `deltas`.
pub fn membrane_forces(deltas: &[f64]) -> Result<Vec<f64>, TheoryFailure> {
    let m = MembraneShell::default();
    let mut prev = None;
    let mut out = Vec::with_capacity(deltas.len());
    for &d in deltas {
        let s = m.solve_depth(d, prev.as_ref()).map_err(fail)?;
        out.push(s.force());
        prev = Some(s);
    }
    Ok(out)
}

/// F(Δ) of the tension-field (wrinkled) shell, increasing `deltas` > Δ_c.
pub fn tension_field_forces(deltas: &[f64]) -> Result<Vec<f64>, TheoryFailure> {
    let m = TensionField::default();
    let mut prev = None;
    let mut out = Vec::with_capacity(deltas.len());
    for &d in deltas {
        let s = m.solve_depth(d, prev.as_ref()).map_err(fail)?;
        out.push(s.force());
        prev = Some(s);
    }
    Ok(out)
}
