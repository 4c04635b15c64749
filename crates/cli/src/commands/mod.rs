//! The subcommands of the program.

pub mod axisym;
pub mod constants;
pub mod curve;
pub mod fit;
pub mod paper;
pub mod paper_sim;
pub mod simulate;
pub mod stability;
pub mod tension_field;
pub mod wrinkles;

use serde_json::{json, Map, Value};

/// A JSON number, or null when not finite (JSON has no NaN or infinity).
pub fn num(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

/// An ordered record from `(key, value)` pairs.
pub fn record(pairs: Vec<(&str, Value)>) -> Map<String, Value> {
    pairs.into_iter().map(|(k, v)| (k.to_string(), v)).collect()
}

/// Units of the dimensionless quantities (SI eq. ndim:p>0), for table and CSV headers.
pub const UNITS: &[(&str, &str)] = &[
    ("delta", "δR/ℓ_p²"),
    ("delta_c", "δR/ℓ_p²"),
    ("force", "f/(pℓ_p²)"),
    ("force_c", "f/(pℓ_p²)"),
    ("stiffness", "f/(pRδ)"),
    ("hoop_min", "pR"),
    ("rho_hoop_min", "ℓ_p"),
    ("rho_c", "ℓ_p"),
    ("compressive_zone", "ℓ_p"),
    ("l_inner", "ℓ_p"),
    ("l_outer", "ℓ_p"),
    ("c", "pRℓ_p"),
];

/// The solver statistics of a record (JSON only: tables and CSV leave objects out).
pub fn solver_stats(stats: &shellindent_bvp::Stats) -> Value {
    json!({
        "nodes": stats.nodes,
        "newton_iterations": stats.newton_iterations,
        "rounds": stats.rounds,
        "max_rms_residual": num(stats.max_rms_residual),
        "max_bc_residual": num(stats.max_bc_residual),
    })
}

/// The one accuracy knob of every command that solves a model (`--tol`).
///
/// Its meaning: the relative tolerance of the collocation solver, the RMS residual of the
/// differential equations relative to the solution, and the boundary residual. What a user
/// asks for is the accuracy of F, L_I and L_O: measured against the independent references
/// of bench/REFERENCE.md (`crates/cli/tests/range.rs`), F is right to about `tol/100` relative
/// (the default 1e-6 gives F to 1e-8 or better), L_O to about tol/10 and L_I to about tol.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct ToleranceArgs {
    /// Relative tolerance of the solver, in [1e-12, 1e-2]: the collocation residual relative
    /// to the solution. F comes out right to about tol/100 relative (the default 1e-6 gives
    /// F to 1e-8 or better), L_O to about tol/10, L_I to about tol.
    #[arg(long, default_value_t = DEFAULT_TOL, value_name = "TOL")]
    pub tol: f64,
}

/// The default `--tol`.
pub const DEFAULT_TOL: f64 = 1e-6;

impl ToleranceArgs {
    /// The tolerance, checked to lie in [1e-12, 1e-2].
    pub fn tol(&self) -> anyhow::Result<f64> {
        let t = self.tol;
        if t.is_finite() && (1e-12..=1e-2).contains(&t) {
            Ok(t)
        } else {
            anyhow::bail!(
                "--tol = {t} is out of range: the solver tolerance must lie in [1e-12, 1e-2]"
            )
        }
    }
}

/// Reject at once a depth beyond what a model accepts (`max`:
/// [`shellindent_theory::model::MAX_DEPTH`] for the tension field,
/// [`shellindent_theory::model::MEMBRANE_MAX_DEPTH`] for the membrane), before any work.
pub fn check_max_depth(deltas: &[f64], max: f64, model: &str) -> anyhow::Result<()> {
    if let Some(d) = deltas.iter().find(|&&d| d.is_nan() || d > max) {
        anyhow::bail!("Δ = {d:e} is out of range: {model} accepts depths up to Δ = {max:e}");
    }
    Ok(())
}
