//! The problem a caller hands to the solver.
//!
//! A boundary-value problem on `[a, b]`:
//!
//! ```text
//!   y'(x) = f(x, y, p) + S y / (x - a),        g(y(a), y(b), p) = 0,
//! ```
//!
//! with `y` of dimension `n`, unknown parameters `p` of dimension `k` and `n + k` boundary
//! residuals `g`. The optional singular term `S y / (x - a)` follows scipy's `solve_bvp`: at
//! `x = a` the solver uses `y'(a) = (I - S)^{-1} f(a, y(a), p)`, which is the limit of the
//! equation for a solution that is regular there; the caller must include the necessary
//! condition `S y(a) = 0` among its boundary conditions.
//!
//! All matrices are dense and row-major: `dfdy[i * n + j] = ∂f_i/∂y_j`.

/// A two-point boundary-value problem with unknown parameters.
pub trait BvpProblem {
    /// The number of first-order equations, `n`.
    fn dimension(&self) -> usize;

    /// The number of unknown parameters, `k` (default 0).
    fn parameters(&self) -> usize {
        0
    }

    /// The regular right-hand side `f(x, y, p)`, written into `f` (length `n`).
    fn rhs(&self, x: f64, y: &[f64], p: &[f64], f: &mut [f64]);

    /// The Jacobians `∂f/∂y` (`n × n`) and `∂f/∂p` (`n × k`), row-major.
    ///
    /// Return `false` (the default) to let the solver use forward differences.
    fn rhs_jacobian(
        &self,
        _x: f64,
        _y: &[f64],
        _p: &[f64],
        _dfdy: &mut [f64],
        _dfdp: &mut [f64],
    ) -> bool {
        false
    }

    /// The boundary residuals `g(y(a), y(b), p)`, written into `g` (length `n + k`).
    fn bc(&self, ya: &[f64], yb: &[f64], p: &[f64], g: &mut [f64]);

    /// The Jacobians of the boundary residuals: `∂g/∂y(a)`, `∂g/∂y(b)` (each `(n+k) × n`)
    /// and `∂g/∂p` (`(n+k) × k`), row-major.
    ///
    /// Return `false` (the default) to let the solver use forward differences.
    fn bc_jacobian(
        &self,
        _ya: &[f64],
        _yb: &[f64],
        _p: &[f64],
        _dga: &mut [f64],
        _dgb: &mut [f64],
        _dgp: &mut [f64],
    ) -> bool {
        false
    }

    /// The matrix `S` of the singular term `S y / (x - a)` (`n × n`, row-major), if any.
    fn singular_term(&self) -> Option<Vec<f64>> {
        None
    }
}
