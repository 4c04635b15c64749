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
//! - [`energies`]: gas work, stretching, the slaving condition and the wrinkle number;
//! - [`curve`]: the regimes (linear, axisymmetric, wrinkled, isometry) and the force curve
//!   stitched from the models;
//! - [`model`]: the one interface of the models ([`Model`], [`ModelSolution`]), and
//!   [`continuation`]: the one continuation driver and its failure policy;
//! - [`roots`], [`quadrature`]: the numerics the models share.
//!
//! Every equation cited by its LaTeX label (`fvk1:p>0`, `FTzeta`) is mapped to the equation
//! as printed and to the code in `docs/EQUATIONS.md`.

pub mod asymptotics;
pub mod bending;
pub mod continuation;
pub mod curve;
pub mod energies;
pub mod membrane;
pub mod model;
pub mod onset;
pub mod point_load_core;
pub mod quadrature;
pub mod roots;
pub mod scales;
pub mod stability;
pub mod tension_field;

pub use model::{Control, Model, ModelSolution, Profiles};
pub use scales::{Scales, Shell};

/// Every error of the theory: bad input (a value outside the range where the theory
/// applies), a question a model cannot answer, a solver that did not converge (with its
/// statistics) or reached a non-physical state.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TheoryError {
    #[error("{name} = {value} is outside the accepted range {range}")]
    OutOfRange {
        name: &'static str,
        value: f64,
        range: &'static str,
    },
    #[error("the solver did not converge for {what}: {status:?}, {message} (Newton iterations {iterations}, refinement rounds {rounds}, mesh nodes {nodes}, max RMS residual {residual:.2e})")]
    NotConverged {
        what: String,
        status: shellindent_bvp::Status,
        message: String,
        iterations: usize,
        rounds: usize,
        nodes: usize,
        residual: f64,
    },
    #[error("the boundary-value solver rejected its input: {0}")]
    Bvp(#[from] shellindent_bvp::BvpError),
    #[error("{0}")]
    NotApplicable(String),
    #[error("{0}")]
    NonPhysical(String),
}

impl TheoryError {
    /// The error for a solution that did not converge, with its statistics.
    pub fn not_converged(what: impl Into<String>, sol: &shellindent_bvp::Solution) -> Self {
        Self::not_converged_with(what, sol.status, sol.message.clone(), &sol.stats)
    }

    /// The same from the status, message and statistics of a solve.
    pub fn not_converged_with(
        what: impl Into<String>,
        status: shellindent_bvp::Status,
        message: String,
        stats: &shellindent_bvp::Stats,
    ) -> Self {
        TheoryError::NotConverged {
            what: what.into(),
            status,
            message,
            iterations: stats.newton_iterations,
            rounds: stats.rounds,
            nodes: stats.nodes,
            residual: stats.max_rms_residual,
        }
    }
}
