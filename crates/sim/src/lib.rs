//! Shell simulator (issue 6): meshes, discrete shell energy, pressure, indenter, Newton solver.
//!
//! * [`mesh`]: graded ring meshes of caps, spheres and zones, with quality report;
//! * [`shell`]: per-element energy (membrane + bending) with gradient and Hessian;
//! * [`model`]: global DOFs, constraints, assembly into a fixed sparse pattern;
//! * [`solver`]: Newton with line search, sparse Cholesky, Hessian shifts;
//! * [`config`], [`run`]: the simulation protocol (inflation, indentation), checkpoints;
//! * [`output`]: VTU/PVD files for ParaView.
#![allow(clippy::needless_range_loop)] // index loops mirror the formulas

pub mod config;
pub mod jet;
pub mod mesh;
pub mod model;
pub mod output;
pub mod run;
pub mod shell;
pub mod solver;
