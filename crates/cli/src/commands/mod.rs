//! The subcommands of the program.

pub mod axisym;
pub mod constants;
pub mod curve;
pub mod paper;
pub mod paper_sim;
pub mod simulate;
pub mod simulate_tables;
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
