//! Damped Newton on the collocation equations (scipy's `solve_newton`; see [`crate::solver`]
//! step 1), with its work arrays kept across iterations and refinement rounds.

use crate::almost_block_diagonal::{BlockJacobian, Factorization};
use crate::collocation::{jacobian_blocks, residuals_into, Boundary, Collocation, Rhs};
use crate::problem::BvpProblem;
use crate::solver::{Method, Stats};

/// How a Newton solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Newton {
    Converged,
    Stopped,
    Singular,
}

/// Arrays of the Newton iterations, kept across iterations and mesh-refinement rounds so
/// that an iteration allocates nothing once the mesh is fixed.
#[derive(Default)]
pub(crate) struct Workspace {
    factorization: Option<Factorization>,
    lobatto: crate::collocation::JacobianWork,
    mirk: crate::mirk6::JacobianWork,
    trial: Collocation,
    residual: Vec<f64>,
    step: Vec<f64>,
    step_new: Vec<f64>,
    solve: Vec<f64>,
    y_new: Vec<f64>,
    p_new: Vec<f64>,
    tol_r: Vec<f64>,
    /// The affine-invariant cost `|J⁻¹ r|²` at the start of the last Newton solve and of
    /// its last iterate: their ratio tells a Newton solve that was still converging when
    /// its iterations ran out from one that stalled.
    pub(crate) first_cost: f64,
    pub(crate) last_cost: f64,
}

impl Workspace {
    /// `last_cost / first_cost` of the last Newton solve (1 when it took no step).
    pub(crate) fn cost_reduction(&self) -> f64 {
        if self.first_cost > 0.0 && self.first_cost.is_finite() && self.last_cost.is_finite() {
            self.last_cost / self.first_cost
        } else {
            1.0
        }
    }
}

/// `out = (a, b)`.
fn stack_into(a: &[f64], b: &[f64], out: &mut Vec<f64>) {
    out.clear();
    out.extend_from_slice(a);
    out.extend_from_slice(b);
}

/// Damped Newton on the collocation equations (scipy's `solve_newton`). Returns how it
/// ended; `col` and `bres` hold the collocation and boundary residuals of the final iterate.
#[allow(clippy::too_many_arguments)]
pub(crate) fn newton<P: BvpProblem + ?Sized>(
    rhs: &Rhs<'_, P>,
    bc: &Boundary<'_, P>,
    method: Method,
    x: &[f64],
    y: &mut Vec<f64>,
    p: &mut Vec<f64>,
    tol: f64,
    bc_tol: f64,
    stats: &mut Stats,
    ws: &mut Workspace,
    col: &mut Collocation,
    bres: &mut Vec<f64>,
) -> Newton {
    let (n, k) = (rhs.n, rhs.k);
    let m = x.len();
    // The collocation residual relates to the residual at the midpoint by r_mid = 1.5 r / h;
    // Newton stops 1.5 orders of magnitude below the requested tolerance.
    ws.tol_r.clear();
    ws.tol_r
        .extend((0..m - 1).map(|i| 2.0 / 3.0 * (x[i + 1] - x[i]) * 5e-2 * tol));
    const MAX_JACOBIANS: usize = 4;
    const MAX_ITER: usize = 8;
    const SIGMA: f64 = 0.2;
    const TAU: f64 = 0.5;
    const TRIALS: usize = 4;

    let residuals_into = |x: &[f64], y: &[f64], p: &[f64], col: &mut Collocation| match method {
        Method::Lobatto4 => residuals_into(rhs, x, y, p, col),
        Method::Mirk6 => crate::mirk6::residuals_into(rhs, x, y, p, col),
    };
    residuals_into(x, y, p, col);
    bres.resize(n + k, 0.0);
    bc.eval_into(&y[..n], &y[(m - 1) * n..], p, bres);
    let mut jac = BlockJacobian::zeros(n, k, m);
    let size = m * n + k;
    ws.step.resize(size, 0.0);
    ws.step_new.resize(size, 0.0);
    let mut cost = 0.0;
    let mut jacobians = 0;
    let mut recompute = true;
    ws.y_new.clone_from(y);
    ws.p_new.clone_from(p);
    ws.first_cost = f64::NAN;
    ws.last_cost = f64::NAN;
    for _ in 0..MAX_ITER {
        stats.newton_iterations += 1;
        if recompute {
            match method {
                Method::Lobatto4 => jacobian_blocks(rhs, x, y, p, col, &mut jac, &mut ws.lobatto),
                Method::Mirk6 => {
                    crate::mirk6::jacobian_blocks(rhs, x, y, p, col, &mut jac, &mut ws.mirk)
                }
            }
            bc.jacobian(&y[..n], &y[(m - 1) * n..], p, bres, &mut jac);
            jacobians += 1;
            stats.factorizations += 1;
            let factored = match ws.factorization.as_mut() {
                Some(f) => f.refactor(&jac),
                None => Factorization::new(&jac).map(|f| {
                    ws.factorization = Some(f);
                }),
            };
            if factored.is_err() {
                ws.factorization = None;
                return Newton::Singular;
            }
            stack_into(&col.res, bres, &mut ws.residual);
            if let Some(f) = ws.factorization.as_ref() {
                f.solve_into(&ws.residual, &mut ws.step, &mut ws.solve);
            }
            cost = dot(&ws.step, &ws.step);
            if ws.first_cost.is_nan() {
                ws.first_cost = cost;
            }
        }
        let Some(fact) = ws.factorization.as_ref() else {
            return Newton::Singular;
        };
        let mut alpha = 1.0;
        let mut cost_new = f64::INFINITY;
        for trial in 0..=TRIALS {
            for (v, (yo, s)) in ws.y_new.iter_mut().zip(y.iter().zip(&ws.step)) {
                *v = yo - alpha * s;
            }
            for (j, v) in ws.p_new.iter_mut().enumerate() {
                *v = p[j] - alpha * ws.step[m * n + j];
            }
            residuals_into(x, &ws.y_new, &ws.p_new, &mut ws.trial);
            bc.eval_into(&ws.y_new[..n], &ws.y_new[(m - 1) * n..], &ws.p_new, bres);
            stack_into(&ws.trial.res, bres, &mut ws.residual);
            fact.solve_into(&ws.residual, &mut ws.step_new, &mut ws.solve);
            cost_new = dot(&ws.step_new, &ws.step_new);
            if !cost_new.is_finite() {
                cost_new = f64::INFINITY;
            }
            if cost_new < (1.0 - 2.0 * alpha * SIGMA) * cost {
                break;
            }
            if trial < TRIALS {
                alpha *= TAU;
            }
        }
        std::mem::swap(y, &mut ws.y_new);
        std::mem::swap(p, &mut ws.p_new);
        ws.last_cost = cost_new;
        std::mem::swap(col, &mut ws.trial);
        // The test has a floor at the rounding error of y_{i+1} - y_i, which on very short
        // intervals is larger than tol_r.
        let tol_r = &ws.tol_r;
        let converged = col.res.iter().enumerate().all(|(idx, r)| {
            let round = 64.0 * f64::EPSILON * (1.0 + y[idx].abs() + y[idx + n].abs());
            r.abs() < (tol_r[idx / n] * (1.0 + col.f_mid[idx].abs())).max(round)
        }) && bres.iter().all(|r| r.abs() < bc_tol);
        if converged {
            return Newton::Converged;
        }
        if jacobians == MAX_JACOBIANS {
            break;
        }
        if alpha == 1.0 {
            std::mem::swap(&mut ws.step, &mut ws.step_new);
            cost = cost_new;
            recompute = false;
        } else {
            recompute = true;
        }
    }
    Newton::Stopped
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
