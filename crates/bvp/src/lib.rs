//! # shellindent-bvp
//!
//! A fourth-order collocation solver for boundary-value problems of ordinary differential
//! equations, of the kind of MATLAB's `bvp4c` and scipy's `solve_bvp` (Kierzenka &
//! Shampine 2001): 3-stage Lobatto IIIA collocation with a C¹ cubic solution, control of the
//! RMS residual estimated by 5-point Lobatto quadrature, mesh refinement by node insertion,
//! and a damped Newton method with an affine-invariant test ([`Method::Lobatto4`], the
//! default). [`Method::Mirk6`] selects the sixth-order MIRK method of BVP_SOLVER instead
//! ([`mirk6`]: sixth-order interpolant, O(h⁵) defect control, predictive refinement).
//!
//! ```text
//!   y' = f(x, y, p) + S y / (x - a),  a ≤ x ≤ b,     g(y(a), y(b), p) = 0
//! ```
//!
//! It knows no physics. Multipoint problems (regions joined at interior points that may be
//! unknowns) are solved through [`multipoint`], which maps every region onto `[0, 1]`.
//!
//! The Newton step is solved by Gaussian elimination with partial pivoting arranged for the
//! block structure of the collocation Jacobian ([`almost_block_diagonal`]), in time linear in
//! the number of mesh nodes: by windows of dense rows ([`window_elimination`]), or by sparse
//! rows when the blocks are large and mostly zeros ([`sparse_elimination`]). The work arrays
//! of the Newton iterations are kept across iterations and refinement rounds.
//!
//! ```
//! use shellindent_bvp::{solve, BvpProblem, Guess, Options};
//!
//! /// y'' = -y, y(0) = 0, y(π/2) = 1: the solution is sin x.
//! struct Sine;
//! impl BvpProblem for Sine {
//!     fn dimension(&self) -> usize { 2 }
//!     fn rhs(&self, _x: f64, y: &[f64], _p: &[f64], f: &mut [f64]) {
//!         f[0] = y[1];
//!         f[1] = -y[0];
//!     }
//!     fn bc(&self, ya: &[f64], yb: &[f64], _p: &[f64], g: &mut [f64]) {
//!         g[0] = ya[0];
//!         g[1] = yb[0] - 1.0;
//!     }
//! }
//! let x: Vec<f64> = (0..5).map(|i| i as f64 * std::f64::consts::FRAC_PI_8).collect();
//! let guess = Guess::from_fn(x, vec![], |_| vec![0.5, 0.5]);
//! let sol = solve(&Sine, guess, &Options::with_tol(1e-8)).unwrap();
//! assert!(sol.converged());
//! assert!((sol.eval(1.0)[0] - 1f64.sin()).abs() < 1e-8);
//! ```

// `!(a < b)` is the NaN-safe form of the tolerance tests (a NaN residual must fail them), and
// the numerical kernels index several arrays by the same loop variable.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod almost_block_diagonal;
pub mod collocation;
mod interpolant;
pub mod mirk6;
pub mod multipoint;
mod newton;
mod problem;
pub mod reference_problems;
mod scratch;
mod solver;
pub mod sparse_elimination;
pub mod window_elimination;

pub use interpolant::Interpolant;
pub use problem::BvpProblem;
pub use solver::{rms_residuals, solve, Guess, Method, Options, Solution, Stats, Status};

/// Bad input to [`solve`]: the problem was not attempted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BvpError {
    #[error("wrong length of the {what}: expected {expected}, got {got}")]
    Dimension {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    #[error("the {what} has a non-finite value {value} at index {index}")]
    NonFinite {
        what: &'static str,
        index: usize,
        value: f64,
    },
    #[error("the mesh must increase strictly: x[{index}] = {value} follows {previous}")]
    MeshNotIncreasing {
        index: usize,
        previous: f64,
        value: f64,
    },
    #[error("the interval [a, b] = [{a}, {b}] must have a < b")]
    Interval { a: f64, b: f64 },
    #[error("{name} = {value} must be a finite number > 0")]
    Tolerance { name: &'static str, value: f64 },
    #[error("I - S is singular, so the singular term S y/(x-a) admits no regular solution")]
    SingularTerm,
}
