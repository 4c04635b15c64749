//! The base states of one τ on one mesh by the chord method (simplified Newton): the
//! collocation equations of the base problem ([`super::base`], Lobatto IIIA on the fixed
//! mesh of the chain, moment scaled by [`crate::bending::equations::moment_scale`]) are
//! solved from a guess by `y ← y − J⁻¹ r(y)` with one factorized Jacobian `J` kept for every
//! state of the chain, instead of a Jacobian and a factorization per Newton step.
//!
//! The states of a chain lie within a few per cent in Δ of each other, so `J` at one of them
//! is close to the Jacobian at another: the iteration contracts by a factor of order
//! ‖J⁻¹(J(y) − J)‖ ∝ the relative distance in Δ, ~1e-3, per step, and from the secant guess
//! (an error O(δΔ²)) one or two steps reach the tolerance. A step costs one evaluation of the
//! collocation residuals and one back-substitution, against the Jacobian (analytic, at 2m − 1
//! points) and the O(m) elimination of a Newton step, which took most of a base-state solve.
//! Where the steps stop contracting by at least [`CONTRACTION`] the Jacobian is recomputed
//! at the current iterate (a Newton step) and kept from then on.
//!
//! The converged test is the one of the library's Newton solver (`shellindent_bvp::newton`):
//! every collocation residual below `(2/3) h · 5e-2 tol (1 + |f_mid|)` (with its floor at
//! the rounding of `y_{i+1} − y_i`) and every boundary residual below `tol`, and at least
//! one step is taken from the guess, as Newton's method does.

use super::base::{base_problem, BaseState, IM};
use crate::bending::equations;
use shellindent_bvp::almost_block_diagonal::{BlockJacobian, Factorization};
use shellindent_bvp::collocation::{
    jacobian_blocks, residuals_into, Boundary, Collocation, JacobianWork, Rhs,
};
use shellindent_bvp::{rms_residuals, Interpolant, Method, Solution, Stats, Status};

/// Largest ratio of successive step norms accepted before the Jacobian is recomputed.
const CONTRACTION: f64 = 0.25;

/// Largest number of chord steps of one solve.
const MAX_STEPS: usize = 12;

/// Largest number of Jacobians recomputed in one solve.
const MAX_JACOBIANS: usize = 2;

/// The chord solver of one chain: its mesh, τ, domain and the factorized Jacobian.
pub(crate) struct FixedMesh {
    tau: f64,
    x: Vec<f64>,
    s0: f64,
    rho_inf: f64,
    tol: f64,
    factorization: Option<Factorization>,
    /// Jacobians computed and chord steps taken (statistics).
    pub jacobians: usize,
    pub steps: usize,
    col: Collocation,
    work: JacobianWork,
    residual: Vec<f64>,
    step: Vec<f64>,
    solve_work: Vec<f64>,
    bres: Vec<f64>,
    tol_r: Vec<f64>,
}

impl FixedMesh {
    /// The solver on the mesh of `reference`, with the Newton tolerance `tol` of the chain.
    pub fn new(reference: &BaseState, tol: f64) -> Self {
        let (s0, sb) = reference.sol.interpolant.domain();
        let x = reference.sol.x.clone();
        let tol_r = (0..x.len() - 1)
            .map(|i| 2.0 / 3.0 * (x[i + 1] - x[i]) * 5e-2 * tol)
            .collect();
        FixedMesh {
            tau: reference.tau,
            x,
            s0,
            rho_inf: sb.exp(),
            tol,
            factorization: None,
            jacobians: 0,
            steps: 0,
            col: Collocation::default(),
            work: JacobianWork::default(),
            residual: vec![],
            step: vec![],
            solve_work: vec![],
            bres: vec![],
            tol_r,
        }
    }

    /// Whether `b` lies on this mesh.
    pub fn holds(&self, b: &BaseState) -> bool {
        b.sol.x == self.x
    }

    /// The state at depth Δ from the guess `y` (node-major, the bending model's variables) and
    /// F, or `None` when the iteration does not converge (the caller falls back to Newton's
    /// method or refinement).
    pub fn solve(&mut self, delta: f64, mut y: Vec<f64>, force: f64) -> Option<BaseState> {
        let n = 5;
        let m = self.x.len();
        if y.len() != m * n {
            return None;
        }
        let ms = equations::moment_scale(self.tau);
        y.chunks_mut(n).for_each(|c| c[IM] /= ms);
        let mut p = vec![force];
        let problem = base_problem(self.tau, delta, self.s0, self.rho_inf, ms);
        let rhs = Rhs::new(&problem, self.x[0], None, None);
        let bc = Boundary::new(&problem);
        self.bres.resize(n + 1, 0.0);
        residuals_into(&rhs, &self.x, &y, &p, &mut self.col);
        bc.eval_into(&y[..n], &y[(m - 1) * n..], &p, &mut self.bres);
        let mut jacobians = 0;
        let mut last = f64::INFINITY;
        let mut converged = false;
        for _ in 0..MAX_STEPS {
            if self.factorization.is_none() {
                if jacobians == MAX_JACOBIANS {
                    return None;
                }
                let mut jac = BlockJacobian::zeros(n, 1, m);
                jacobian_blocks(&rhs, &self.x, &y, &p, &self.col, &mut jac, &mut self.work);
                bc.jacobian(&y[..n], &y[(m - 1) * n..], &p, &self.bres, &mut jac);
                self.factorization = Some(Factorization::new(&jac).ok()?);
                jacobians += 1;
                self.jacobians += 1;
                last = f64::INFINITY;
            }
            let f = self.factorization.as_ref()?;
            self.residual.clear();
            self.residual.extend_from_slice(&self.col.res);
            self.residual.extend_from_slice(&self.bres);
            self.step.resize(m * n + 1, 0.0);
            f.solve_into(&self.residual, &mut self.step, &mut self.solve_work);
            let size = self.step.iter().map(|v| v * v).sum::<f64>().sqrt();
            if !size.is_finite() {
                self.factorization = None;
                return None;
            }
            if size > CONTRACTION * last {
                // Not contracting: a Newton step from here (the Jacobian at this iterate).
                self.factorization = None;
                continue;
            }
            last = size;
            for (v, s) in y.iter_mut().zip(&self.step) {
                *v -= s;
            }
            p[0] -= self.step[m * n];
            self.steps += 1;
            residuals_into(&rhs, &self.x, &y, &p, &mut self.col);
            bc.eval_into(&y[..n], &y[(m - 1) * n..], &p, &mut self.bres);
            if self.passes(&y) {
                converged = true;
                break;
            }
        }
        if !converged || !p[0].is_finite() || p[0] <= 0.0 || !y.iter().all(|v| v.is_finite()) {
            return None;
        }
        let mut yp = self.col.f.clone();
        y.chunks_mut(n).for_each(|c| c[IM] *= ms);
        yp.chunks_mut(n).for_each(|c| c[IM] *= ms);
        let interpolant = Interpolant::new(self.x.clone(), y.clone(), yp.clone(), n);
        let stats = Stats {
            nodes: m,
            max_bc_residual: self.bres.iter().fold(0.0, |a, v| a.max(v.abs())),
            ..Default::default()
        };
        let sol = Solution {
            status: Status::Converged,
            message: "the chord iteration converged on the fixed mesh".to_string(),
            stats,
            x: self.x.clone(),
            y,
            yp,
            p: p.clone(),
            rms_residuals: vec![],
            interpolant,
            method: Method::Lobatto4,
        };
        Some(BaseState {
            tau: self.tau,
            delta,
            force: p[0],
            sol,
        })
    }

    /// `b` (a state of this chain) with the RMS residuals of its intervals as the library's
    /// solver measures them, which an adaptive solve started from it coarsens its mesh by
    /// (`Solution::coarsened_mesh`); a state that has them already is returned as it is.
    pub fn with_residuals(&mut self, b: &BaseState) -> BaseState {
        let mut out = b.clone();
        if !b.sol.rms_residuals.is_empty() || !self.holds(b) {
            return out;
        }
        let n = 5;
        let ms = equations::moment_scale(self.tau);
        let mut y = b.sol.y.clone();
        y.chunks_mut(n).for_each(|c| c[IM] /= ms);
        let problem = base_problem(self.tau, b.delta, self.s0, self.rho_inf, ms);
        let rhs = Rhs::new(&problem, self.x[0], None, None);
        residuals_into(&rhs, &self.x, &y, &b.sol.p, &mut self.col);
        let spline = Interpolant::new(self.x.clone(), y, self.col.f.clone(), n);
        out.sol.rms_residuals = rms_residuals(&rhs, &spline, &self.x, &b.sol.p, &self.col);
        out.sol.stats.max_rms_residual = out.sol.rms_residuals.iter().copied().fold(0.0, f64::max);
        out
    }

    /// Newton's converged test of the library (see the module documentation).
    fn passes(&self, y: &[f64]) -> bool {
        let n = 5;
        self.col.res.iter().enumerate().all(|(idx, r)| {
            let round = 64.0 * f64::EPSILON * (1.0 + y[idx].abs() + y[idx + n].abs());
            r.abs() < (self.tol_r[idx / n] * (1.0 + self.col.f_mid[idx].abs())).max(round)
        }) && self.bres.iter().all(|r| r.abs() < self.tol)
    }
}
