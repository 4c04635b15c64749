//! Shell simulator (issue 6): meshes, discrete shell energy, pressure, indenter, Newton solver.
//!
//! * [`mesh`]: graded ring meshes of caps, spheres and zones, with quality report;
//! * [`shell`]: per-element energy (membrane + bending) and the pressure potential;
//! * [`element`], [`midedge`]: their gradients and Hessians (closed form; nested jets as
//!   the reference);
//! * [`model`]: global DOFs, constraints, energy and its assembly;
//! * [`pattern`]: the fixed sparse pattern of the Hessian and its fill-reducing ordering;
//! * [`contact`]: the rigid indenter tip (penalty);
//! * [`solver`]: Newton with line search, sparse Cholesky, Hessian shifts;
//! * [`config`], [`run`]: the simulation protocol (inflation, indentation), checkpoints;
//! * [`output`]: VTU/PVD files for ParaView;
//! * [`wrinkles`], [`tables`]: the paper's measurements on a state and the tables of a run
//!   (`wrinkles.csv`, per-ring profiles and spectra);
//! * [`modes`], [`spectrum`], [`stability`]: the lowest Hessian eigenpairs, azimuthal
//!   spectra, the onset of wrinkling and branch switching;
//! * [`seeding`]: equilibria seeded with a chosen wrinkle number (energy against m);
//! * [`wrinkle_mesh`]: meshes sized for the expected wrinkles;
//! * [`mesh_transfer`]: a state of one mesh carried onto another mesh of the same shell;
//! * [`cyclic_symmetry`]: pure-m states on one sector of an m-fold symmetric mesh;
//! * [`pure_m`]: pure-m wrinkled states loaded on the sector (energy against m);
//! * [`dual`], [`dynamic_relaxation`], [`shell_relaxation`]: gradient-only evaluation and
//!   damped fictitious dynamics (FIRE, under-damped) that can hop between metastable states.
#![allow(clippy::needless_range_loop)] // index loops mirror the formulas

pub mod axisymmetric_reference;
pub mod config;
pub mod contact;
pub mod cyclic_symmetry;
pub mod dual;
pub mod dynamic_relaxation;
pub mod element;
pub mod energy_problem;
pub mod inexact_newton;
pub mod jet;
pub mod mesh;
pub mod mesh_transfer;
pub mod midedge;
pub mod model;
pub mod modes;
pub mod ordered_sum;
pub mod output;
pub mod pattern;
pub mod pure_m;
pub mod run;
pub mod seeding;
pub mod shell;
pub mod shell_relaxation;
pub mod solver;
pub mod spectrum;
pub mod stability;
pub mod tables;
pub mod wrinkle_mesh;
pub mod wrinkles;
