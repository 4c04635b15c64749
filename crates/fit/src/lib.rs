//! # shellindent-fit
//!
//! The pressure p and the stretching stiffness Y = Et of a thin pressurized spherical shell
//! from a measured force–depth curve of point indentation, with the theory of Vella,
//! Ebrahimi, Vaziri & Davidovitch (EPL 2015) as the model:
//!
//! - [`measured_curve`]: reading the data (columns, units, uncertainties);
//! - [`force_model`]: the model force curve, regime by regime, tabulated once;
//! - [`tabulation`]: the tables and their interpolation error;
//! - [`levenberg_marquardt`]: the least-squares solver;
//! - [`estimator`]: the fit, its start, identifiability, intervals and residuals;
//! - [`shell_theory`]: the only module that calls `shellindent-theory`.

pub mod estimator;
pub mod force_model;
pub mod levenberg_marquardt;
pub mod measured_curve;
pub mod shell_theory;
pub mod tabulation;
