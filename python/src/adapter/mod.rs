//! The one place where the package meets the library crates: [`theory`] (the models of
//! `shellindent-theory`), [`stability`] (its linear-stability onset), [`fit`] (the fit of a
//! measured curve, `shellindent-fit`) and [`simulation`] (the shell simulator of
//! `shellindent-sim`).
//!
//! Every call into a library crate goes through these modules and comes back as plain
//! structs (vectors and numbers, no Python types), so that a change of a library's
//! interface is absorbed here and nowhere else, and so that the work can run with the GIL
//! released (everything here is `Send`).

pub mod fit;
pub mod simulation;
pub mod stability;
pub mod theory;

use shellindent_theory::TheoryError;

/// The counters of one boundary-value solve (the solve that produced a solution).
#[derive(Debug, Clone, Default)]
pub struct Stats {
    pub status: String,
    pub nodes: usize,
    pub newton_iterations: usize,
    pub rounds: usize,
    pub factorizations: usize,
    pub max_rms_residual: f64,
    pub max_bc_residual: f64,
}

impl Stats {
    /// The statistics of a solution (the models return converged solutions only).
    pub(crate) fn of_solution(s: &shellindent_bvp::Stats) -> Self {
        Stats {
            status: format!("{:?}", shellindent_bvp::Status::Converged),
            nodes: s.nodes,
            newton_iterations: s.newton_iterations,
            rounds: s.rounds,
            factorizations: s.factorizations,
            max_rms_residual: s.max_rms_residual,
            max_bc_residual: s.max_bc_residual,
        }
    }
}

/// Why a call failed: bad input (a `ValueError` in Python) or a solver that did not converge
/// (a `ConvergenceError`), each with the library's one-line message.
#[derive(Debug, Clone)]
pub enum Failure {
    BadInput(String),
    NotConverged {
        message: String,
        /// The depth Δ of a sweep that failed, when the failure is at one.
        depth: Option<f64>,
        stats: Option<Stats>,
    },
    /// The simulator's Newton solver failed at a load step, even after halving it.
    SimulationFailed {
        message: String,
        stats: simulation::NewtonStats,
    },
}

impl Failure {
    pub(crate) fn at_depth(self, delta: f64) -> Self {
        match self {
            Failure::NotConverged { message, stats, .. } => Failure::NotConverged {
                message,
                depth: Some(delta),
                stats,
            },
            other => other,
        }
    }
}

impl From<TheoryError> for Failure {
    fn from(e: TheoryError) -> Self {
        let message = e.to_string();
        match e {
            TheoryError::OutOfRange { .. } | TheoryError::NotApplicable(_) => {
                Failure::BadInput(message)
            }
            TheoryError::NotConverged {
                status,
                iterations,
                rounds,
                nodes,
                residual,
                ..
            } => Failure::NotConverged {
                message,
                depth: None,
                stats: Some(Stats {
                    status: format!("{status:?}"),
                    nodes,
                    newton_iterations: iterations,
                    rounds,
                    max_rms_residual: residual,
                    ..Stats::default()
                }),
            },
            // A solver that reached a non-physical state or was handed a bad guess: a
            // failure of the solve, not of the input.
            TheoryError::Bvp(_) | TheoryError::NonPhysical(_) => Failure::NotConverged {
                message,
                depth: None,
                stats: None,
            },
        }
    }
}

pub(crate) fn check_depths(deltas: &[f64]) -> Result<(), Failure> {
    match deltas.iter().find(|d| !(d.is_finite() && **d > 0.0)) {
        Some(d) => Err(Failure::BadInput(format!(
            "the indentation depth Δ = {d} is outside the accepted range (0, ∞)"
        ))),
        None => Ok(()),
    }
}

pub(crate) fn check_poisson(nu: f64) -> Result<(), Failure> {
    if nu > -1.0 && nu < 0.5 {
        Ok(())
    } else {
        Err(Failure::BadInput(format!(
            "Poisson's ratio ν = {nu} is outside the accepted range (-1, 0.5)"
        )))
    }
}

pub(crate) fn check_tau(tau: f64) -> Result<(), Failure> {
    if tau.is_finite() && tau > 0.0 {
        Ok(())
    } else {
        Err(Failure::BadInput(format!(
            "the dimensionless pressure τ = {tau} is outside the accepted range (0, ∞)"
        )))
    }
}

/// The order that sorts `values` increasingly (ties in their order).
pub(crate) fn increasing(values: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    order
}

/// `sorted[k]` belongs at `order[k]`: back to the caller's order.
pub(crate) fn unsort<S>(order: &[usize], sorted: Vec<S>) -> Result<Vec<S>, Failure> {
    let mut out: Vec<Option<S>> = (0..order.len()).map(|_| None).collect();
    for (&i, s) in order.iter().zip(sorted) {
        out[i] = Some(s);
    }
    out.into_iter()
        .collect::<Option<Vec<S>>>()
        .ok_or_else(|| Failure::BadInput("internal: a depth was not solved".into()))
}
