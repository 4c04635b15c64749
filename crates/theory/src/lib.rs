//! # shellindent-theory
//!
//! The theory of the point indentation of a thin, pressurized, spherical elastic shell, after
//! Vella, Ebrahimi, Vaziri & Davidovitch, *Wrinkling reveals a new isometry of pressurized
//! elastic shells*, EPL 2015 (main text and supplementary information, "SI" below):
//!
//! - [`scales`]: SI units and the dimensionless variables of the SI;
//! - [`bending`]: the axisymmetric shell with bending (finite τ);
//! - [`membrane`]: the axisymmetric membrane shell (τ = ∞), hoop stress allowed to turn
//!   compressive; [`onset`]: where it first does (Δ_c, ρ_c);
//! - [`tension_field`]: the wrinkled shell (far-from-threshold tension field);
//! - [`asymptotics`]: its large-indentation limit;
//! - [`energies`]: gas work, stretching, the slaving condition and the wrinkle number.

pub mod asymptotics;
pub mod bending;
pub mod continuation;
pub mod energies;
pub mod membrane;
pub mod onset;
pub mod point_load_core;
pub mod quadrature;
pub mod scales;
pub mod stability;
pub mod tension_field;

pub use scales::{Scales, Shell};

/// A value outside the range where the theory applies, or a solver that did not converge.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TheoryError {
    #[error("{name} = {value} is outside the accepted range {range}")]
    OutOfRange {
        name: &'static str,
        value: f64,
        range: &'static str,
    },
    #[error("the solver did not converge for {what}: {status:?}, {message} (Newton iterations {iterations}, mesh nodes {nodes}, max RMS residual {residual:.2e})")]
    NotConverged {
        what: String,
        status: shellindent_bvp::Status,
        message: String,
        iterations: usize,
        nodes: usize,
        residual: f64,
    },
    #[error("{0}")]
    Bvp(#[from] shellindent_bvp::BvpError),
    #[error("{0}")]
    NotApplicable(String),
}

impl TheoryError {
    /// The error for a solution that did not converge, with its statistics.
    pub fn not_converged(what: impl Into<String>, sol: &shellindent_bvp::Solution) -> Self {
        TheoryError::NotConverged {
            what: what.into(),
            status: sol.status,
            message: sol.message.clone(),
            iterations: sol.stats.newton_iterations,
            nodes: sol.stats.nodes,
            residual: sol.stats.max_rms_residual,
        }
    }
}
