//! Errors as Python exceptions: bad input is a `ValueError`, a solver that did not converge a
//! [`ConvergenceError`] (a `RuntimeError`) carrying the solver statistics in its `stats`
//! attribute (a dict, or `None` where the failure came before a solve) and the depth Δ of a
//! sweep that failed in `delta` (or `None`; a failed simulation gives its load step and
//! depth δ in metres in `stats`). The message is the library's one line.

use crate::adapter::Failure;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    shellindent,
    ConvergenceError,
    PyRuntimeError,
    "A solver did not converge. `stats` holds its statistics (status, nodes, newton_iterations, \
     rounds, factorizations, max_rms_residual, max_bc_residual) or None, `delta` the depth Δ of \
     a sweep that failed there or None."
);

/// The Python exception of a failure.
pub fn to_py(py: Python<'_>, f: Failure) -> PyErr {
    match f {
        Failure::BadInput(message) => PyValueError::new_err(message),
        Failure::SimulationFailed { message, stats } => {
            let err = ConvergenceError::new_err(message);
            let attach = || -> PyResult<()> {
                let v = err.value(py);
                v.setattr("stats", crate::newton_dict(py, &stats)?)?;
                v.setattr("delta", py.None())?;
                Ok(())
            };
            match attach() {
                Ok(()) => err,
                Err(e) => e,
            }
        }
        Failure::NotConverged {
            message,
            depth,
            stats,
        } => {
            let err = ConvergenceError::new_err(message);
            let attach = || -> PyResult<()> {
                let v = err.value(py);
                match &stats {
                    Some(s) => v.setattr("stats", crate::stats_dict(py, s)?)?,
                    None => v.setattr("stats", py.None())?,
                }
                v.setattr("delta", depth)?;
                Ok(())
            };
            match attach() {
                Ok(()) => err,
                Err(e) => e,
            }
        }
    }
}
