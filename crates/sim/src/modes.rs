//! Stability of an equilibrium: the lowest eigenpairs of the Hessian, found by shift-invert
//! Lanczos on the sparse Cholesky factorization the Newton solver already uses.
//!
//! # The eigenproblem
//! `H v = λ M v` over the free DOFs, with `H` the assembled Hessian of the total energy and
//! `M` a diagonal *lumped metric* that makes the eigenvalues mesh-independent quantities of
//! the continuum (a stiffness per area, Pa/m): node coordinates weigh the node's share of the
//! reference area `A_i = Σ_f Ā_f/3`, edge angles weigh `A_e ℓ_e²` (the edge's share of area
//! `Σ_f Ā_f/3` times its squared length, which turns a rotation into a displacement). The
//! sign of λ, hence stability, does not depend on the metric (Sylvester's law of inertia);
//! the zero crossing of the lowest eigenvalue along a loading path does not either.
//!
//! # Shift-invert Lanczos
//! With a shift `σ < λ_min`, `K = H − σM` is positive definite and `A = K⁻¹M` is
//! self-adjoint in the M-inner product with eigenvalues `θ = 1/(λ − σ)`; the largest θ are
//! the lowest λ. Lanczos with full (twice repeated) M-orthogonal reorthogonalization builds
//! `A Q_j = Q_j T_j + β_j q_{j+1} e_jᵀ`; the Ritz pairs `(θ_i, Q_j s_i)` of the tridiagonal
//! `T_j` have residual `‖A y − θ y‖_M = |β_j s_{ji}|` (Parlett, *The Symmetric Eigenvalue
//! Problem*, 1998, §13.1; Ericsson & Ruhe, Math. Comp. 35, 1980, for the spectral
//! transformation). One Cholesky factorization and one triangular solve per Lanczos step.
//! The shift starts at 0 (the Hessian of a stable state is positive definite) and moves down
//! by decades of the problem's scale until `K` factorizes.

use crate::model::ShellModel;
use crate::solver::Factorizer;

/// Lowest eigenpairs of `H v = λ M v`.
#[derive(Clone, Debug)]
pub struct Eigenpairs {
    /// eigenvalues, ascending \[Pa/m with the lumped metric\]
    pub values: Vec<f64>,
    /// M-orthonormal eigenvectors (all DOFs; zero at fixed DOFs)
    pub vectors: Vec<Vec<f64>>,
    /// relative residuals `‖H y − λ M y‖_{M⁻¹} / (|λ − σ| ‖y‖_M)`
    pub residuals: Vec<f64>,
    /// the shift σ used
    pub shift: f64,
    /// Lanczos steps (= triangular solves)
    pub steps: usize,
    /// numeric factorizations (one per shift tried)
    pub factorizations: usize,
}

/// Options of [`lowest_eigenpairs`].
#[derive(Clone, Copy, Debug)]
pub struct EigenOptions {
    /// number of eigenpairs wanted
    pub count: usize,
    /// Lanczos step limit
    pub max_steps: usize,
    /// convergence: `|β_j s_ji| ≤ tol · θ_i` for the wanted pairs
    pub tol: f64,
    /// the factorizer already holds the Cholesky factor of `H` itself (σ = 0), as after a
    /// Newton solve that ended at a stable state: the first factorization is skipped
    pub factored_at_zero: bool,
    /// a shift to try first (ignored with `factored_at_zero`): a negative σ below the lowest
    /// eigenvalue expected, as 1.5 λ₁ of a nearby unstable state. Where `H − σM` does not
    /// factorize there, σ moves down by decades from it. None: σ = 0, then decades of the
    /// problem's scale (`−10⁻⁷ s, −10⁻⁶ s, …`, s = mean diag H / mean M) — at an unstable
    /// state one failed numeric factorization per decade above λ₁ (four to five on the
    /// τ = 52.5 meshes near the onset, where λ₁ ≈ −10⁷ … −10⁸ Pa/m)
    pub first_shift: Option<f64>,
}

impl Default for EigenOptions {
    fn default() -> Self {
        EigenOptions {
            count: 6,
            max_steps: 200,
            tol: 1e-8,
            factored_at_zero: false,
            first_shift: None,
        }
    }
}

/// Why the eigen-solve failed.
#[derive(Debug, thiserror::Error)]
pub enum EigenError {
    /// no shift below the spectrum was found
    #[error("no positive definite shifted Hessian down to shift {shift:e}")]
    NoShift {
        /// the last shift tried
        shift: f64,
    },
    /// the dense tridiagonal eigen-solve failed
    #[error("tridiagonal eigen-solve failed")]
    Tridiagonal,
    /// not converged within the step limit
    #[error("Lanczos not converged in {steps} steps (worst relative residual {residual:e})")]
    NotConverged {
        /// steps taken
        steps: usize,
        /// worst residual of the wanted pairs
        residual: f64,
    },
}

/// The lumped metric `M` (see the module doc); zero at fixed DOFs.
pub fn lumped_metric(model: &ShellModel) -> Vec<f64> {
    let nn = model.n_nodes();
    let mut m = vec![0.0; model.ndof()];
    let nodes = &model.mesh.nodes;
    for (f, t) in model.mesh.tris.iter().enumerate() {
        let (a, b, c) = (nodes[t[0]], nodes[t[1]], nodes[t[2]]);
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let w = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        let area = 0.5 * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        for &i in t {
            for c in 0..3 {
                m[3 * i + c] += area / 3.0;
            }
        }
        for &e in &model.topo.face_edges[f] {
            let ed = model.topo.edges[e];
            let (p, q) = (nodes[ed[0]], nodes[ed[1]]);
            let l2 = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2);
            m[3 * nn + e] += area / 3.0 * l2;
        }
    }
    for (d, v) in m.iter_mut().enumerate() {
        if model.fixed[d] {
            *v = 0.0;
        }
    }
    m
}

/// `y = H x` for the symmetric matrix stored as the upper triangle in the model's pattern.
pub fn symmetric_product(model: &ShellModel, hval: &[f64], x: &[f64], y: &mut [f64]) {
    let p = &model.pattern;
    y.iter_mut().for_each(|v| *v = 0.0);
    for j in 0..p.n {
        for k in p.col_ptr[j]..p.col_ptr[j + 1] {
            let i = p.row_idx[k];
            y[i] += hval[k] * x[j];
            if i != j {
                y[j] += hval[k] * x[i];
            }
        }
    }
}

fn m_dot(m: &[f64], a: &[f64], b: &[f64]) -> f64 {
    m.iter().zip(a).zip(b).map(|((w, x), y)| w * x * y).sum()
}

/// The `count` lowest eigenpairs of `H v = λ M v` over the free DOFs, `hval` being the
/// assembled Hessian (values in the model's pattern, fixed rows as [`ShellModel::assemble`]
/// leaves them). `fact` holds the symbolic analysis of the pattern; its numeric factor is
/// overwritten.
pub fn lowest_eigenpairs<M: crate::solver::EnergyProblem + ?Sized>(
    model: &M,
    fact: &mut Factorizer,
    hval: &[f64],
    metric: &[f64],
    opts: &EigenOptions,
) -> Result<Eigenpairs, EigenError> {
    let n = model.ndof();
    let free: Vec<usize> = (0..n).filter(|&d| !model.fixed()[d]).collect();
    let count = opts.count.clamp(1, free.len().max(1));
    // scale of the spectrum: mean diagonal ratio
    let (mut sh, mut sm) = (0.0, 0.0);
    for &d in &free {
        sh += hval[model.pattern().diag(d)].abs();
        sm += metric[d];
    }
    let scale = if sm > 0.0 { sh / sm } else { 1.0 };
    // shift below the spectrum
    let mut shifted = hval.to_vec();
    let mut shift = 0.0;
    let mut factorizations = 0;
    let mut ok = false;
    let hint = opts
        .first_shift
        .filter(|s| !opts.factored_at_zero && s.is_finite() && *s < 0.0);
    for k in 0..16 {
        if let Some(s0) = hint {
            shift = s0 * 10f64.powi(k);
        } else if k > 0 {
            shift = -scale * 1e-7 * 10f64.powi(k - 1);
        }
        for &d in &free {
            let p = model.pattern().diag(d);
            shifted[p] = hval[p] - shift * metric[d];
        }
        if k == 0 && opts.factored_at_zero {
            ok = true;
            break;
        }
        factorizations += 1;
        if fact.factorize(model, &shifted) {
            ok = true;
            break;
        }
    }
    if !ok {
        return Err(EigenError::NoShift { shift });
    }
    let max_steps = opts.max_steps.min(free.len()).max(count + 1);
    let mut q: Vec<Vec<f64>> = Vec::new();
    let (mut alpha, mut beta): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
    // deterministic start vector, free DOFs only
    let mut v = vec![0.0; n];
    for &d in &free {
        v[d] = 1.0 + 0.5 * ((d as f64) * 0.618_033_988_75).fract() + (d as f64 * 1.3).sin();
    }
    let nv = m_dot(metric, &v, &v).sqrt();
    v.iter_mut().for_each(|x| *x /= nv);
    q.push(v);
    let mut w = vec![0.0; n];
    let mut worst = f64::INFINITY;
    let mut steps = 0;
    loop {
        let j = q.len() - 1;
        for d in 0..n {
            w[d] = metric[d] * q[j][d];
        }
        fact.solve(&mut w);
        for d in 0..n {
            if model.fixed()[d] {
                w[d] = 0.0;
            }
        }
        steps += 1;
        let a = m_dot(metric, &q[j], &w);
        alpha.push(a);
        for _ in 0..2 {
            for qi in &q {
                let c = m_dot(metric, qi, &w);
                for d in 0..n {
                    w[d] -= c * qi[d];
                }
            }
        }
        let b = m_dot(metric, &w, &w).sqrt();
        let k = alpha.len();
        let check = k >= count + 4 && (k % 5 == 0 || k >= max_steps || b <= 1e-14 * a.abs());
        if check {
            let (theta, s) = tridiagonal_eigen(&alpha, &beta)?;
            // largest θ first
            // the lowest pair to `tol`, the others to √tol (near-degenerate pairs, as the
            // cos/sin pairs of an axisymmetric shell, converge slowly and matter less)
            worst = 0.0;
            let mut done = true;
            for i in 0..count.min(k) {
                let idx = k - 1 - i;
                let r = (b * s[(k - 1, idx)]).abs() / theta[idx].abs();
                worst = f64::max(worst, r);
                done &= r <= if i == 0 { opts.tol } else { opts.tol.sqrt() };
            }
            if done || k >= max_steps || b <= 1e-14 * a.abs() {
                let lowest = (b * s[(k - 1, k - 1)]).abs() / theta[k - 1].abs();
                if lowest > opts.tol.sqrt() {
                    return Err(EigenError::NotConverged {
                        steps,
                        residual: lowest,
                    });
                }
                let mut values = Vec::new();
                let mut vectors = Vec::new();
                let mut residuals = Vec::new();
                for i in 0..count.min(k) {
                    let idx = k - 1 - i;
                    let mut y = vec![0.0; n];
                    for (l, ql) in q.iter().enumerate().take(k) {
                        let c = s[(l, idx)];
                        for d in 0..n {
                            y[d] += c * ql[d];
                        }
                    }
                    values.push(shift + 1.0 / theta[idx]);
                    residuals.push((b * s[(k - 1, idx)]).abs() / theta[idx].abs());
                    vectors.push(y);
                }
                return Ok(Eigenpairs {
                    values,
                    vectors,
                    residuals,
                    shift,
                    steps,
                    factorizations,
                });
            }
        }
        if k >= max_steps {
            return Err(EigenError::NotConverged {
                steps,
                residual: worst,
            });
        }
        beta.push(b);
        let next: Vec<f64> = w.iter().map(|x| x / b).collect();
        q.push(next);
    }
}

/// Eigenvalues (ascending) and eigenvectors (columns) of the symmetric tridiagonal matrix
/// with diagonal `a` and off-diagonal `b` (dense, faer).
fn tridiagonal_eigen(a: &[f64], b: &[f64]) -> Result<(Vec<f64>, faer::Mat<f64>), EigenError> {
    let k = a.len();
    let t = faer::Mat::<f64>::from_fn(k, k, |i, j| {
        if i == j {
            a[i]
        } else if i == j + 1 {
            b[j]
        } else if j == i + 1 {
            b[i]
        } else {
            0.0
        }
    });
    let evd = t
        .self_adjoint_eigen(faer::Side::Lower)
        .map_err(|_| EigenError::Tridiagonal)?;
    let s = evd.S().column_vector();
    let vals: Vec<f64> = (0..k).map(|i| s[i]).collect();
    Ok((vals, evd.U().to_owned()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A crumpled clamped cap: an indefinite Hessian (several negative eigenvalues).
    fn crumpled() -> (ShellModel, Vec<f64>) {
        let m = ShellModel::clamped_test_cap(0.5, 0.12, 0.01);
        let mut x = m.x_ref.clone();
        for (d, v) in x.iter_mut().enumerate() {
            if !m.fixed[d] {
                *v += 0.03 * ((d as f64) * 1.37).sin();
            }
        }
        (m, x)
    }

    /// Dense reference: eigenvalues of `M^{-1/2} H M^{-1/2}` over the free DOFs.
    fn dense_eigenvalues(m: &ShellModel, h: &[f64], metric: &[f64]) -> Vec<f64> {
        let free: Vec<usize> = (0..m.ndof()).filter(|&d| !m.fixed[d]).collect();
        let mut pos = vec![usize::MAX; m.ndof()];
        for (k, &d) in free.iter().enumerate() {
            pos[d] = k;
        }
        let nf = free.len();
        let mut a = faer::Mat::<f64>::zeros(nf, nf);
        let p = &m.pattern;
        for j in 0..p.n {
            for k in p.col_ptr[j]..p.col_ptr[j + 1] {
                let i = p.row_idx[k];
                if pos[i] == usize::MAX || pos[j] == usize::MAX {
                    continue;
                }
                let v = h[k] / (metric[i] * metric[j]).sqrt();
                a[(pos[i], pos[j])] = v;
                a[(pos[j], pos[i])] = v;
            }
        }
        a.self_adjoint_eigenvalues(faer::Side::Lower)
            .expect("dense evd")
    }

    /// Shift-invert Lanczos against a dense eigen-solve on a small mesh, at an indefinite
    /// state (the shift search is exercised) and at the stress-free reference (σ = 0).
    #[test]
    fn lanczos_matches_dense_eigensolver() {
        let (m, x) = crumpled();
        let metric = lumped_metric(&m);
        for state in [x, m.x_ref.clone()] {
            let mut g = vec![0.0; m.ndof()];
            let mut h = vec![0.0; m.pattern.nnz()];
            m.assemble(&state, &mut g, &mut h);
            let dense = dense_eigenvalues(&m, &h, &metric);
            let mut fact = Factorizer::new(&m).expect("symbolic");
            // the pairs above the lowest converge to √tol in the residual, so to ~tol·θ²/gap
            // in the eigenvalue: tol = 1e-12 makes every pair comparable at round-off
            let opts = EigenOptions {
                count: 5,
                tol: 1e-12,
                ..Default::default()
            };
            let ep = lowest_eigenpairs(&m, &mut fact, &h, &metric, &opts).expect("lanczos");
            let scale = dense.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            if fact.factorize(&m, &h) {
                // at the SPD state: the factor of H held by the caller gives the same pairs
                let held = EigenOptions {
                    factored_at_zero: true,
                    ..opts
                };
                let ep2 = lowest_eigenpairs(&m, &mut fact, &h, &metric, &held).expect("lanczos");
                assert_eq!(ep2.factorizations, 0);
                for (a, b) in ep.values.iter().zip(&ep2.values) {
                    assert!((a - b).abs() < 1e-12 * scale, "{a} vs {b}");
                }
            }
            if dense[0] < 0.0 {
                // an unstable state: a first shift 1.5 λ₁ below the lowest eigenvalue (of the
                // dense reference) factorizes at once and gives the same pairs; one above
                // λ₁ (0.5 λ₁) fails and the decades below it are tried
                for (hint, most) in [(1.5 * dense[0], 1), (0.5 * dense[0], 2)] {
                    let hinted = EigenOptions {
                        first_shift: Some(hint),
                        ..opts
                    };
                    let ep3 =
                        lowest_eigenpairs(&m, &mut fact, &h, &metric, &hinted).expect("lanczos");
                    assert!(ep3.factorizations <= most, "{}", ep3.factorizations);
                    assert!(ep3.factorizations < ep.factorizations);
                    assert!(ep3.shift < dense[0] && ep3.shift >= 10.0 * hint);
                    // the lowest pair to tol; the others converge to √tol in the residual
                    // (measured at σ = 5 λ₁: pair 4 at residual 8e-7, its eigenvalue 1.7e-12
                    // of the scale off)
                    for (i, (a, b)) in ep3.values.iter().zip(&dense).enumerate() {
                        let bound = if i == 0 { 1e-12 } else { 1e-10 };
                        assert!((a - b).abs() < bound * scale, "pair {i}: {a} vs {b}");
                    }
                }
            }
            for (i, (l, r)) in ep.values.iter().zip(&dense).enumerate() {
                // measured: ≤ 1e-15 of the spectral radius (round-off); 1e-12 leaves room for
                // another summation order, not for a wrong eigenvalue
                assert!((l - r).abs() < 1e-12 * scale, "pair {i}: {l} vs {r}");
            }
            // the eigenvectors satisfy H y = λ M y
            let mut hy = vec![0.0; m.ndof()];
            for (l, y) in ep.values.iter().zip(&ep.vectors) {
                symmetric_product(&m, &h, y, &mut hy);
                let res = (0..m.ndof())
                    .filter(|&d| !m.fixed[d])
                    .map(|d| ((hy[d] - l * metric[d] * y[d]) / metric[d].sqrt()).powi(2))
                    .sum::<f64>()
                    .sqrt();
                assert!(res < 1e-6 * scale, "residual {res} for λ = {l}");
            }
        }
    }
}
