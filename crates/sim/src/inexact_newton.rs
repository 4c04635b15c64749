//! The Newton direction without a new factorization: preconditioned conjugate gradients on
//! `H_k d = −g_k`, the preconditioner being the Cholesky factor the solver already holds
//! (of an earlier iterate's or load step's Hessian, possibly shifted). Where the Hessian
//! changes little between iterates `P⁻¹H_k` is close to the identity and a few triangular
//! solves replace a numeric factorization (on the 66.5k-node wrinkle mesh a factorization
//! costs about 50 triangular solves).
//!
//! Inexact Newton (Dembo, Eisenstat & Steihaug, SIAM J. Numer. Anal. 19, 1982): with the
//! forcing term `‖H_k d + g_k‖ ≤ η_k ‖g_k‖`, `η_k → 0` like `‖g_k‖`, the convergence stays
//! quadratic, and with `η_k ~ ‖g_k‖^{1/2}` of order 3/2. Here `η_k` is the square root of
//! the relative force residual of the iterate (clamped to `[1e-6, 1e-2]`: each Newton
//! iteration gains at least two decades while far from the solution), measured in the
//! preconditioner's norm `rᵀP⁻¹r`. PCG is the
//! classical algorithm (Saad, *Iterative Methods for Sparse Linear Systems*, 2nd ed.,
//! Alg. 9.1); a direction of non-positive curvature `pᵀH_k p ≤ 0` ends it (the Hessian is
//! not positive definite there: the caller factorizes, shifts or follows the saddle, as it
//! did before), as does reaching the iteration limit (the preconditioner is stale: the
//! caller refactorizes).
//!
//! With the phase pinned (`constraint = Some(T₀)`, [`crate::solver::phase_pinning`]) the
//! solve is projected PCG with the constraint preconditioner [P T₀; T₀ᵀ 0] (Gould, Hribar &
//! Nocedal, SIAM J. Sci. Comput. 23, 2001): each preconditioned residual P⁻¹r is projected
//! onto T₀⊥ in the P-metric (`z − w ⟨T₀, z⟩/⟨T₀, w⟩`, `w = P⁻¹T₀`, one more triangular
//! solve per call), so every iterate satisfies ⟨T₀, d⟩ = 0 and CG minimizes the quadratic
//! model on T₀⊥; its curvature test then sees the Hessian on T₀⊥ only (the pinned rotation's
//! near-zero eigenvalue is out of the Krylov space).

use crate::solver::EnergyProblem;
use crate::solver::Factorizer;

/// How a preconditioned CG solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CgOutcome {
    /// the forcing term was met
    Converged,
    /// a direction of non-positive curvature was met
    NegativeCurvature,
    /// the iteration limit was reached
    IterationLimit,
}

/// Solves `H d = −g` over the free DOFs by PCG with the factor held by `fact` as the
/// preconditioner, to `sqrt(rᵀz / r₀ᵀz₀) ≤ eta` (z the preconditioned residual). `d` is
/// zero at fixed DOFs. With `constraint = Some(T₀)` the minimizer of the quadratic model on
/// ⟨T₀, d⟩ = 0 (module doc). Returns the outcome and the iterations (each one triangular
/// solve pair and one product with `H`).
#[allow(clippy::too_many_arguments)] // the solver's state, passed apart
pub fn preconditioned_cg<M: EnergyProblem + ?Sized>(
    model: &M,
    fact: &mut Factorizer,
    hval: &[f64],
    grad: &[f64],
    eta: f64,
    max_iter: usize,
    constraint: Option<&[f64]>,
    d: &mut [f64],
) -> (CgOutcome, usize) {
    let n = grad.len();
    let free = |v: &mut [f64]| {
        for (k, x) in v.iter_mut().enumerate() {
            if model.fixed()[k] {
                *x = 0.0;
            }
        }
    };
    // P⁻¹T₀ and ⟨T₀, P⁻¹T₀⟩ for the projection
    let projector = match constraint {
        Some(t) => {
            let mut w = t.to_vec();
            fact.solve(&mut w);
            free(&mut w);
            let tw = dot(t, &w);
            if tw.is_nan() || tw <= 0.0 {
                // P is not positive definite: as a non-positive rᵀz below
                return (CgOutcome::NegativeCurvature, 0);
            }
            Some((t, w, tw))
        }
        None => None,
    };
    let project = |z: &mut [f64]| {
        if let Some((t, w, tw)) = &projector {
            let a = dot(t, z) / tw;
            for (zk, wk) in z.iter_mut().zip(w) {
                *zk -= a * wk;
            }
        }
    };
    d.iter_mut().for_each(|v| *v = 0.0);
    let mut r: Vec<f64> = (0..n)
        .map(|k| if model.fixed()[k] { 0.0 } else { -grad[k] })
        .collect();
    let mut z = r.clone();
    fact.solve(&mut z);
    free(&mut z);
    project(&mut z);
    let mut rz = dot(&r, &z);
    let rz0 = rz;
    if rz0.is_nan() || rz0 <= 0.0 {
        // zero gradient (nothing to solve) or a preconditioner that is not positive definite
        return (
            if rz0 == 0.0 {
                CgOutcome::Converged
            } else {
                CgOutcome::NegativeCurvature
            },
            0,
        );
    }
    let mut p = z.clone();
    let mut hp = vec![0.0; n];
    for it in 1..=max_iter {
        model.pattern().sym_matvec(hval, &p, &mut hp);
        free(&mut hp);
        let php = dot(&p, &hp);
        if php.is_nan() || php <= 0.0 {
            return (CgOutcome::NegativeCurvature, it);
        }
        let alpha = rz / php;
        for k in 0..n {
            d[k] += alpha * p[k];
            r[k] -= alpha * hp[k];
        }
        z.copy_from_slice(&r);
        fact.solve(&mut z);
        free(&mut z);
        project(&mut z);
        let rz_new = dot(&r, &z);
        if rz_new.sqrt() <= eta * rz0.sqrt() {
            return (CgOutcome::Converged, it);
        }
        let beta = rz_new / rz;
        rz = rz_new;
        for k in 0..n {
            p[k] = z[k] + beta * p[k];
        }
    }
    (CgOutcome::IterationLimit, max_iter)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{Mesh, Sizing};
    use crate::model::ShellModel;
    use crate::shell::Material;

    /// A clamped cap, deformed: PCG preconditioned by the factor of the Hessian
    /// of another state solves the Hessian system of this one to the forcing term, checked
    /// against the direct solve with this state's own factor; with its own factor as the
    /// preconditioner it converges in one iteration (P⁻¹H = I).
    #[test]
    fn pcg_with_a_stale_factor_matches_the_direct_solve() {
        let mesh = Mesh::cap(1.0, 0.5, &Sizing::uniform(0.1), 0);
        let mat = Material {
            young: 1.0,
            poisson: 0.3,
            thickness: 0.02,
        };
        let mut m = ShellModel::new(mesh, mat, 0.0);
        let e = m.mesh.edge_ring();
        m.clamp_ring(e);
        let bump = |s: f64| {
            let mut x = m.x_ref.clone();
            for (k, v) in x.iter_mut().enumerate().take(3 * m.n_nodes()) {
                if !m.fixed[k] {
                    *v += s * ((k as f64) * 0.37).sin();
                }
            }
            x
        };
        let (xa, xb) = (bump(0.0), bump(3e-4));
        let n = m.ndof();
        let (mut ga, mut ha) = (vec![0.0; n], vec![0.0; m.pattern.nnz()]);
        let (mut gb, mut hb) = (vec![0.0; n], vec![0.0; m.pattern.nnz()]);
        m.assemble(&xa, &mut ga, &mut ha);
        m.assemble(&xb, &mut gb, &mut hb);
        let mut fact = Factorizer::new(&m).expect("symbolic");
        assert!(fact.factorize(&m, &hb), "the test state must be stable");
        let mut direct: Vec<f64> = (0..n)
            .map(|k| if m.fixed[k] { 0.0 } else { -gb[k] })
            .collect();
        fact.solve(&mut direct);
        let mut d = vec![0.0; n];
        let (out, its) = preconditioned_cg(&m, &mut fact, &hb, &gb, 1e-10, 5, None, &mut d);
        assert_eq!((out, its), (CgOutcome::Converged, 1));
        assert!(fact.factorize(&m, &ha));
        let (out, its) = preconditioned_cg(&m, &mut fact, &hb, &gb, 1e-10, 200, None, &mut d);
        assert_eq!(out, CgOutcome::Converged);
        assert!(its > 1, "a stale factor is not exact: {its}");
        let scale = direct.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let err = d
            .iter()
            .zip(&direct)
            .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
        // η = 1e-10 in the P-norm: the error is of that order relative to the solution
        assert!(err <= 1e-7 * scale, "{err} vs {scale}");
        // an indefinite Hessian is reported, not solved
        let mut hneg = hb.clone();
        for k in 0..n {
            if !m.fixed[k] {
                hneg[m.pattern.diag(k)] -= 10.0 * hb[m.pattern.diag(k)].abs();
            }
        }
        let (out, _) = preconditioned_cg(&m, &mut fact, &hneg, &gb, 1e-10, 50, None, &mut d);
        assert_eq!(out, CgOutcome::NegativeCurvature);
    }
}
