//! The driver: damped Newton on the collocation equations, residual control, mesh refinement.
//!
//! The algorithm is that of Kierzenka & Shampine (2001, *ACM TOMS* 27, 299), as implemented
//! in MATLAB's `bvp4c` and scipy's `solve_bvp`:
//!
//! 1. Solve the collocation equations ([`crate::collocation`]) by a damped Newton method with
//!    an affine-invariant test: a step `Δ = J⁻¹ r` is accepted with the largest
//!    `α ∈ {1, ½, ¼, …}` for which `|J⁻¹ r(z - αΔ)|² < (1 - 2ασ)|Δ|²` (σ = 0.2), the same
//!    factorized `J` being kept while full steps are taken. Unlike `solve_bvp`, a Newton
//!    solve that runs out of iterations while still converging (its cost fell by 100 or
//!    more) goes on from its last iterate on the same mesh before any refinement, up to
//!    three times: refining by the residuals of an unconverged iterate multiplies the mesh
//!    (a 200-node mesh became 83 227 nodes and failed in the tension-field model at tol 1e-8).
//! 2. Measure on each interval the RMS of the relative residual `(S'(x) - F(x, S)) / (1 + |F|)`
//!    of the C¹ cubic `S`, by 5-point Lobatto quadrature (the residual vanishes at the ends and
//!    the midpoint is already known, so 2 new evaluations at `x_{i+½} ± h/2 √(3/7)`).
//! 3. Where it exceeds `tol`, insert one node (two, where it exceeds `100 tol`) and go to 1
//!    with the interpolated solution as the guess; stop when every interval passes and the
//!    boundary residuals are below `bc_tol`.

use crate::collocation::{invert, Boundary, Collocation, Rhs};
use crate::newton::{newton, Newton, Workspace};
use crate::problem::BvpProblem;
use crate::{BvpError, Interpolant};

/// The discretization.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Three-stage Lobatto IIIA collocation with the C¹ cubic (fourth order; `bvp4c`,
    /// scipy's `solve_bvp`): [`crate::collocation`].
    #[default]
    Lobatto4,
    /// The sixth-order MIRK method of Cash & Singhal with a sixth-order C¹ interpolant
    /// (BVP_SOLVER): [`crate::mirk6`].
    Mirk6,
}

impl Method {
    /// Order of the error in `y`, at the nodes and between them.
    pub fn order(self) -> u32 {
        match self {
            Method::Lobatto4 => 4,
            Method::Mirk6 => 6,
        }
    }
    /// Order in `h` of the controlled residual (the defect of the interpolant).
    pub fn residual_order(self) -> u32 {
        self.order() - 1
    }
}

/// Options of [`solve`]; [`Options::default`] matches scipy's defaults except `max_nodes`.
#[derive(Debug, Clone)]
pub struct Options {
    /// Tolerance on the RMS relative residual of each interval (scipy's `tol`, default 1e-3).
    pub tol: f64,
    /// Tolerance on the boundary residuals (default: `tol`).
    pub bc_tol: Option<f64>,
    /// Largest mesh allowed (default 100 000 nodes).
    pub max_nodes: usize,
    /// Largest number of mesh-refinement rounds before giving up (default 100).
    pub max_rounds: usize,
    /// Solve the collocation equations on the given mesh only, without measuring the
    /// residual or refining (for convergence studies; default false). The status is then
    /// `Converged` when Newton's method converged and the boundary residuals are below
    /// `bc_tol`, whatever the RMS residual.
    pub fixed_mesh: bool,
    /// The discretization (default [`Method::Lobatto4`]).
    pub method: Method,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            tol: 1e-3,
            bc_tol: None,
            max_nodes: 100_000,
            max_rounds: 100,
            fixed_mesh: false,
            method: Method::Lobatto4,
        }
    }
}

impl Options {
    /// Options with the given tolerance and the other fields at their defaults.
    pub fn with_tol(tol: f64) -> Self {
        Options {
            tol,
            ..Default::default()
        }
    }
}

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Every interval's residual is below `tol` and the boundary residuals below `bc_tol`.
    Converged,
    /// Refinement would have exceeded `max_nodes`.
    TooManyNodes,
    /// The collocation Jacobian is singular to working precision.
    SingularJacobian,
    /// Newton's method failed to reduce the residuals, or the rounds ran out.
    NoConvergence,
}

/// Counters of one solve.
#[derive(Debug, Clone, Default)]
pub struct Stats {
    /// Newton iterations over all rounds.
    pub newton_iterations: usize,
    /// Rounds of mesh refinement (Newton solves).
    pub rounds: usize,
    /// Factorizations of the collocation Jacobian.
    pub factorizations: usize,
    /// Evaluations of the right-hand side `f` (including those for difference Jacobians).
    pub function_evaluations: usize,
    /// Evaluations of the Jacobian of `f` (analytic, or one difference quotient set).
    pub jacobian_evaluations: usize,
    /// Nodes of the final mesh.
    pub nodes: usize,
    /// Largest RMS relative residual over the intervals of the final mesh.
    pub max_rms_residual: f64,
    /// Largest absolute boundary residual.
    pub max_bc_residual: f64,
}

/// The outcome of [`solve`]: always returned, converged or not.
#[derive(Debug, Clone)]
pub struct Solution {
    pub status: Status,
    /// A human-readable account of the status.
    pub message: String,
    pub stats: Stats,
    /// The final mesh.
    pub x: Vec<f64>,
    /// Values at the mesh nodes, node-major (`y[i * n + j]`).
    pub y: Vec<f64>,
    /// Derivatives `y'` at the nodes (the singular term included), node-major.
    pub yp: Vec<f64>,
    /// The parameters.
    pub p: Vec<f64>,
    /// RMS relative residual on each interval.
    pub rms_residuals: Vec<f64>,
    /// The C¹ piecewise-polynomial solution, to evaluate anywhere on `[a, b]`.
    pub interpolant: Interpolant,
    /// The discretization used.
    pub method: Method,
}

impl Solution {
    pub fn converged(&self) -> bool {
        self.status == Status::Converged
    }
    /// Number of components `n`.
    pub fn dimension(&self) -> usize {
        self.interpolant.dimension()
    }
    /// Component `j` at every node.
    pub fn component(&self, j: usize) -> Vec<f64> {
        let n = self.dimension();
        self.y.iter().skip(j).step_by(n).copied().collect()
    }
    /// A coarser mesh for the next solve of a continuation, so that meshes do not only grow:
    /// pairs of neighbouring intervals are merged while the estimate of the merged residual
    /// stays below a twentieth of `tol`. The residual scales like `h^q` (`q = 3` for the cubic,
    /// 5 for the sixth-order method), so a merge is estimated at `2^q` times the larger of the
    /// two; merging repeats on the merged mesh.
    pub fn coarsened_mesh(&self, tol: f64) -> Vec<f64> {
        let growth = 2f64.powi(self.method.residual_order() as i32);
        let mut x = self.x.clone();
        let mut r = self.rms_residuals.clone();
        loop {
            let mut nx = Vec::with_capacity(x.len());
            let mut nr = Vec::with_capacity(r.len());
            nx.push(x[0]);
            let mut i = 0;
            let mut merged = false;
            while i < r.len() {
                if i + 1 < r.len() && growth * r[i].max(r[i + 1]) < tol / 20.0 {
                    nr.push(growth * r[i].max(r[i + 1]));
                    nx.push(x[i + 2]);
                    i += 2;
                    merged = true;
                } else {
                    nr.push(r[i]);
                    nx.push(x[i + 1]);
                    i += 1;
                }
            }
            x = nx;
            r = nr;
            if !merged || x.len() < 8 {
                return x;
            }
        }
    }

    /// Values at `x` from the interpolant.
    pub fn eval(&self, x: f64) -> Vec<f64> {
        self.interpolant.eval(x)
    }
}

/// The starting point of a solve: a mesh, values on it and parameter values.
#[derive(Debug, Clone)]
pub struct Guess {
    pub x: Vec<f64>,
    /// Node-major values, `x.len() × n`.
    pub y: Vec<f64>,
    pub p: Vec<f64>,
}

impl Guess {
    /// A guess from a function of `x`.
    pub fn from_fn(x: Vec<f64>, p: Vec<f64>, mut y: impl FnMut(f64) -> Vec<f64>) -> Self {
        let vals = x.iter().flat_map(|&xi| y(xi)).collect();
        Guess { x, y: vals, p }
    }
}

impl Guess {
    /// The same mesh and parameters with values from a function of `x` (for example the
    /// interpolant of a previous solution on a changed mesh).
    pub fn filled(mut self, mut y: impl FnMut(f64) -> Vec<f64>) -> Self {
        self.y = self.x.iter().flat_map(|&xi| y(xi)).collect();
        self
    }
}

impl From<&Solution> for Guess {
    /// Continuation: a previous solution is the next problem's initial guess.
    fn from(s: &Solution) -> Self {
        Guess {
            x: s.x.clone(),
            y: s.y.clone(),
            p: s.p.clone(),
        }
    }
}

fn validate<P: BvpProblem + ?Sized>(problem: &P, g: &Guess, opt: &Options) -> Result<(), BvpError> {
    let n = problem.dimension();
    let k = problem.parameters();
    if n == 0 {
        return Err(BvpError::Dimension {
            what: "problem dimension n",
            expected: 1,
            got: 0,
        });
    }
    if !(opt.tol > 0.0) || !opt.tol.is_finite() {
        return Err(BvpError::Tolerance {
            name: "tol",
            value: opt.tol,
        });
    }
    if opt.tol < 100.0 * f64::EPSILON {
        return Err(BvpError::Tolerance {
            name: "tol (must be ≥ 100 ε ≈ 2.2e-14)",
            value: opt.tol,
        });
    }
    if let Some(b) = opt.bc_tol {
        if !(b > 0.0) || !b.is_finite() {
            return Err(BvpError::Tolerance {
                name: "bc_tol",
                value: b,
            });
        }
    }
    let m = g.x.len();
    if m < 2 {
        return Err(BvpError::Dimension {
            what: "mesh nodes (at least 2)",
            expected: 2,
            got: m,
        });
    }
    if g.y.len() != m * n {
        return Err(BvpError::Dimension {
            what: "initial values (nodes × n)",
            expected: m * n,
            got: g.y.len(),
        });
    }
    if g.p.len() != k {
        return Err(BvpError::Dimension {
            what: "parameter guess",
            expected: k,
            got: g.p.len(),
        });
    }
    if let Some(i) = g.x.iter().position(|v| !v.is_finite()) {
        return Err(BvpError::NonFinite {
            what: "mesh",
            index: i,
            value: g.x[i],
        });
    }
    if !(g.x[0] < g.x[m - 1]) {
        return Err(BvpError::Interval {
            a: g.x[0],
            b: g.x[m - 1],
        });
    }
    for i in 0..m - 1 {
        if !(g.x[i + 1] > g.x[i]) {
            return Err(BvpError::MeshNotIncreasing {
                index: i + 1,
                previous: g.x[i],
                value: g.x[i + 1],
            });
        }
    }
    if let Some(i) = g.y.iter().position(|v| !v.is_finite()) {
        return Err(BvpError::NonFinite {
            what: "initial values",
            index: i,
            value: g.y[i],
        });
    }
    if let Some(i) = g.p.iter().position(|v| !v.is_finite()) {
        return Err(BvpError::NonFinite {
            what: "parameter guess",
            index: i,
            value: g.p[i],
        });
    }
    if let Some(s) = problem.singular_term() {
        if s.len() != n * n {
            return Err(BvpError::Dimension {
                what: "singular term S (n × n)",
                expected: n * n,
                got: s.len(),
            });
        }
    }
    Ok(())
}

/// Solve a boundary-value problem from an initial guess.
///
/// Bad input (lengths, non-finite values, a mesh that does not increase, `tol ≤ 0`) is an
/// error; everything else, failure included, is a [`Solution`] with a [`Status`].
pub fn solve<P: BvpProblem + ?Sized>(
    problem: &P,
    guess: impl Into<Guess>,
    opt: &Options,
) -> Result<Solution, BvpError> {
    let guess: Guess = guess.into();
    validate(problem, &guess, opt)?;
    let n = problem.dimension();
    let a = guess.x[0];
    let (s, d) = match problem.singular_term() {
        Some(s) => {
            let mut i_minus_s = vec![0.0; n * n];
            for r in 0..n {
                for c in 0..n {
                    i_minus_s[r * n + c] = if r == c { 1.0 } else { 0.0 } - s[r * n + c];
                }
            }
            let d = invert(&i_minus_s, n).ok_or(BvpError::SingularTerm)?;
            (Some(s), Some(d))
        }
        None => (None, None),
    };
    let rhs = Rhs::new(problem, a, s, d);
    let bc = Boundary::new(problem);
    let tol = opt.tol;
    let bc_tol = opt.bc_tol.unwrap_or(tol);

    let mut x = guess.x;
    let mut y = guess.y;
    let mut p = guess.p;
    let mut stats = Stats::default();
    let (status, message);
    let method = opt.method;
    let mut ws = Workspace::default();
    let mut col = Collocation::default();
    let mut bc_res = Vec::new();
    let mut rms;
    let mut spline;
    let mut retries = 0;
    loop {
        stats.rounds += 1;
        let outcome = newton(
            &rhs,
            &bc,
            method,
            &x,
            &mut y,
            &mut p,
            tol,
            bc_tol,
            &mut stats,
            &mut ws,
            &mut col,
            &mut bc_res,
        );
        let singular = outcome == Newton::Singular;
        stats.max_bc_residual = bc_res.iter().fold(0.0, |m, v| m.max(v.abs()));
        match method {
            Method::Lobatto4 => {
                spline = Interpolant::new(x.clone(), y.clone(), col.f.clone(), n);
                rms = rms_residuals(&rhs, &spline, &x, &p, &col);
            }
            Method::Mirk6 => {
                spline = crate::mirk6::interpolant(&rhs, &x, &y, &p, &col);
                rms = crate::mirk6::rms_residuals(&rhs, &spline, &x, &p);
            }
        }
        stats.max_rms_residual = rms.iter().copied().fold(0.0, f64::max);
        if !stats.max_rms_residual.is_finite() {
            stats.max_rms_residual = f64::INFINITY;
        }
        let finite = y.iter().chain(&p).all(|v| v.is_finite());
        if singular {
            status = Status::SingularJacobian;
            message = "the collocation Jacobian is singular to working precision".to_string();
            break;
        }
        if !finite {
            status = Status::NoConvergence;
            message = "Newton's iterates became non-finite".to_string();
            break;
        }
        if opt.fixed_mesh {
            if outcome == Newton::Converged && stats.max_bc_residual <= bc_tol {
                status = Status::Converged;
                message = "Newton's method converged on the fixed mesh".to_string();
            } else {
                status = Status::NoConvergence;
                message = format!(
                    "Newton's method did not converge on the fixed mesh of {} nodes (boundary residual {:.3e})",
                    x.len(),
                    stats.max_bc_residual
                );
            }
            break;
        }
        // Nodes to insert in each interval: for the fourth-order method one, or two where the
        // residual exceeds 100 tol (bvp4c, solve_bvp); for the sixth-order method, once
        // Newton's method has converged on this mesh (its residuals are then those of the
        // discretization), as many as its O(h⁵) defect needs to fall to tol/4,
        // `⌈(r/(tol/4))^{1/5}⌉ − 1`, between 1 and 7 (the margin spares most last rounds that
        // would refine one or two intervals); before that, as the fourth-order method.
        let predictive = method == Method::Mirk6 && outcome == Newton::Converged;
        let mut insert = vec![0usize; x.len() - 1];
        let mut added = 0;
        for (i, &r) in rms.iter().enumerate() {
            let nodes = match method {
                _ if !predictive && !(r < 100.0 * tol) => 2,
                _ if !predictive && r > tol => 1,
                Method::Mirk6 if predictive && !(r <= tol) => {
                    let pieces = (r / (0.25 * tol)).powf(0.2).ceil();
                    if pieces.is_finite() {
                        (pieces as usize).clamp(2, 8) - 1
                    } else {
                        7
                    }
                }
                _ => 0,
            };
            insert[i] = nodes;
            added += nodes;
        }
        // A Newton solve that ran out of iterations while still converging (its affine-invariant
        // cost fell by a factor 100 or more), on a mesh that its residuals would refine, goes
        // on from its last iterate on the same mesh instead, up to MAX_RETRIES times: the
        // residuals of an unconverged iterate are not those of the discretization, and
        // refining by them (as `solve_bvp` does) multiplies the mesh where a few more
        // iterations were needed. A solve that stalls is refined as before; one whose
        // residuals already pass is accepted as before.
        const MAX_RETRIES: usize = 3;
        if outcome == Newton::Stopped
            && added > 0
            && retries < MAX_RETRIES
            && ws.cost_reduction() < 1e-2
            && stats.rounds < opt.max_rounds
        {
            retries += 1;
            continue;
        }
        retries = 0;
        if x.len() + added > opt.max_nodes {
            status = Status::TooManyNodes;
            message = format!(
                "refining the mesh of {} nodes would exceed max_nodes = {} (max RMS residual {:.3e}, tol {:.1e})",
                x.len(),
                opt.max_nodes,
                stats.max_rms_residual,
                tol
            );
            break;
        }
        if added > 0 {
            if stats.rounds >= opt.max_rounds {
                status = Status::NoConvergence;
                message = format!(
                    "{} rounds of mesh refinement did not bring the residual below tol (max RMS residual {:.3e})",
                    stats.rounds, stats.max_rms_residual
                );
                break;
            }
            let mut nx = Vec::with_capacity(x.len() + added);
            for i in 0..x.len() - 1 {
                nx.push(x[i]);
                let h = x[i + 1] - x[i];
                let pieces = (insert[i] + 1) as f64;
                for q in 1..=insert[i] {
                    nx.push(x[i] + h * q as f64 / pieces);
                }
            }
            nx.push(x[x.len() - 1]);
            y = spline.eval_many(&nx);
            x = nx;
            continue;
        }
        if stats.max_bc_residual <= bc_tol {
            status = Status::Converged;
            message = "the residuals are below the tolerances".to_string();
            break;
        }
        if stats.rounds >= 10 {
            status = Status::NoConvergence;
            message = format!(
                "the boundary residual {:.3e} stays above bc_tol = {:.1e}",
                stats.max_bc_residual, bc_tol
            );
            break;
        }
    }
    stats.nodes = x.len();
    stats.function_evaluations = rhs.fevals.get();
    stats.jacobian_evaluations = rhs.jevals.get();
    Ok(Solution {
        status,
        message,
        stats,
        yp: spline.node_slopes().to_vec(),
        x,
        y,
        p,
        rms_residuals: rms,
        interpolant: spline,
        method,
    })
}

/// RMS relative residual of the cubic on each interval, by 5-point Lobatto quadrature (the
/// measure of step 2 of [`solve`], for callers that solve the collocation equations of
/// [`crate::collocation`] themselves; `col` holds the residuals at the nodal values of
/// `spline`).
pub fn rms_residuals<P: BvpProblem + ?Sized>(
    rhs: &Rhs<'_, P>,
    spline: &Interpolant,
    x: &[f64],
    p: &[f64],
    col: &Collocation,
) -> Vec<f64> {
    let n = rhs.n;
    let m = x.len();
    let mut out = Vec::with_capacity(m - 1);
    let mut f = vec![0.0; n];
    let mut yv = vec![0.0; n];
    let mut dv = vec![0.0; n];
    let c = 0.5 * (3.0f64 / 7.0).sqrt();
    for i in 0..m - 1 {
        let h = x[i + 1] - x[i];
        let xm = x[i] + 0.5 * h;
        // At the midpoint the residual is 1.5 r_i / h.
        let mut rm = 0.0;
        for j in 0..n {
            let v = 1.5 * col.res[i * n + j] / h / (1.0 + col.f_mid[i * n + j].abs());
            rm += v * v;
        }
        let mut side = 0.0;
        for xs in [xm - c * h, xm + c * h] {
            spline.eval_interval(i, xs, &mut yv, &mut dv);
            rhs.eval(xs, &yv, p, &mut f);
            for j in 0..n {
                let v = (dv[j] - f[j]) / (1.0 + f[j].abs());
                side += v * v;
            }
        }
        out.push((0.5 * (32.0 / 45.0 * rm + 49.0 / 90.0 * side)).sqrt());
    }
    out
}
