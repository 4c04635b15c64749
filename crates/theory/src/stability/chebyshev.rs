//! The independent check: Chebyshev collocation of the mode equations on a mapped domain
//! and a dense generalized eigenvalue solve.
//!
//! The mode equations (module documentation of [`super`]) in s = ln ρ,
//!
//! ```text
//!   L₄w − τ²ρ² S[w] + τ²ρ² K[f] = λ τ²ρ⁴ w,      L₄f − ρ² K[w] = 0,
//! ```
//!
//! are collocated at the N + 1 Chebyshev points `x_j = cos(πj/N)` mapped linearly onto
//! `s ∈ [s_a, s_b]`, with the differentiation matrix of Trefethen (*Spectral Methods in
//! MATLAB*, 2000, ch. 6) and its powers. The rows j = 0, 1 (at s_b) and j = N−1, N (at
//! s_a) of each equation are replaced by the four far-field and the four pole conditions
//! (the same conditions as the boundary-value problem), and the pencil `(A, B)`,
//! `B = diag(τ²ρ⁴)` on the interior rows of the first equation and 0 elsewhere, is solved by
//! QZ (`faer`'s generalized eigendecomposition). λ is the eigenvalue of the operator
//! `τ⁻²∇⁴ − σ:∇∇ + K∇⁻⁴K` (restricted to cos mθ); the real eigenvalue nearest 0 is followed
//! in Δ by the secant method to its zero, the neutral depth.
//!
//! The base state is the same axisymmetric solution (solved at each Δ by
//! [`super::base::solve_from`]), so this checks the discretization and the solver of the
//! linear problem, not the base state. The domain is `ρ_a = max(ρ_c e^{−K/m}, 10⁻²/τ)` to
//! `ρ_b = min(ρ_c e^{K/m}, ρ∞)` with K = 20 (ρ_c the radius of minimum hoop stress): where
//! ρ_a or ρ_b is not at the pole or in the far field, the mode there is below e^{−20} of its
//! peak and the conditions only pin it to zero.

use super::base::{self, BaseState};
use super::mode::{coefficients, far_conditions, pole_conditions};
use faer::linalg::solvers::Solve;
use faer::Mat;

/// The Chebyshev points on [−1, 1] and the first-derivative matrix (row-major).
fn cheb(n: usize) -> (Vec<f64>, Vec<f64>) {
    let np = n + 1;
    let x: Vec<f64> = (0..np)
        .map(|j| (std::f64::consts::PI * j as f64 / n as f64).cos())
        .collect();
    let c =
        |j: usize| if j == 0 || j == n { 2.0 } else { 1.0 } * if j % 2 == 0 { 1.0 } else { -1.0 };
    let mut d = vec![0.0; np * np];
    for i in 0..np {
        for j in 0..np {
            if i != j {
                d[i * np + j] = c(i) / c(j) / (x[i] - x[j]);
            }
        }
    }
    for i in 0..np {
        let s: f64 = (0..np).filter(|&j| j != i).map(|j| d[i * np + j]).sum();
        d[i * np + i] = -s;
    }
    (x, d)
}

/// The Chebyshev points and differentiation matrix (for interpolating a dense mode).
pub(crate) fn cheb_pub(n: usize) -> (Vec<f64>, Vec<f64>) {
    cheb(n)
}

fn matmul(a: &[f64], b: &[f64], n: usize) -> Vec<f64> {
    let mut c = vec![0.0; n * n];
    for i in 0..n {
        for k in 0..n {
            let v = a[i * n + k];
            if v != 0.0 {
                for j in 0..n {
                    c[i * n + j] += v * b[k * n + j];
                }
            }
        }
    }
    c
}

/// The result of one dense solve at fixed Δ.
#[derive(Debug, Clone)]
pub struct DenseEigen {
    /// The lowest real eigenvalue.
    pub lambda: f64,
    /// s at the collocation points and w there (real, max |w| = 1).
    pub s: Vec<f64>,
    pub w: Vec<f64>,
    /// f at the collocation points, in the same normalization.
    pub f: Vec<f64>,
}

/// The dense solve at the base state `b` for wavenumber m with N + 1 points.
pub fn dense_eigen(b: &BaseState, m: f64, n: usize) -> Option<DenseEigen> {
    let tau = b.tau;
    let (_, rc) = b.min_hoop();
    let (sa0, sb0) = b.sol.interpolant.domain();
    let k = 20.0;
    let ra = (rc * (-k / m).exp()).max(1e-2 / tau).max(sa0.exp());
    let rb = (rc * (k / m).exp()).min(sb0.exp());
    let (sa, sb) = (ra.ln(), rb.ln());
    let (x, d1x) = cheb(n);
    let np = n + 1;
    let h = 0.5 * (sb - sa);
    let d1: Vec<f64> = d1x.iter().map(|v| v / h).collect();
    let d2 = matmul(&d1, &d1, np);
    let d3 = matmul(&d2, &d1, np);
    let d4 = matmul(&d3, &d1, np);
    let s: Vec<f64> = x.iter().map(|&xi| sa + h * (xi + 1.0)).collect();
    let dim = 2 * np;
    let mut a = Mat::<f64>::zeros(dim, dim);
    let mut bm = Mat::<f64>::zeros(dim, dim);
    let m2 = m * m;
    let t2 = tau * tau;
    for i in 0..np {
        let r = s[i].exp();
        let r2 = r * r;
        let y = b.y(s[i]);
        let c = coefficients(b.force, s[i], &y);
        for j in 0..np {
            let id = if i == j { 1.0 } else { 0.0 };
            let l4 = d4[i * np + j] - 4.0 * d3[i * np + j]
                + (4.0 - 2.0 * m2) * d2[i * np + j]
                + 4.0 * m2 * d1[i * np + j]
                + m2 * (m2 - 4.0) * id;
            let dd = d2[i * np + j] - d1[i * np + j];
            let dm = d1[i * np + j] - m2 * id;
            let sw = c.p * dd + c.q * dm;
            let kk = c.kt * dd + c.kr * dm;
            a[(i, j)] = l4 - t2 * r2 * sw;
            a[(i, np + j)] = t2 * r2 * kk;
            a[(np + i, np + j)] = l4;
            a[(np + i, j)] = -r2 * kk;
        }
        bm[(i, i)] = t2 * r2 * rc * rc;
    }
    // Boundary rows. The conditions act on scaled derivatives v_k = D^k v / m^k.
    let scaled = |row: usize, k: usize| -> Vec<f64> {
        let dk = match k {
            0 => None,
            1 => Some(&d1),
            2 => Some(&d2),
            _ => Some(&d3),
        };
        (0..np)
            .map(|j| match dk {
                None => {
                    if j == row {
                        1.0
                    } else {
                        0.0
                    }
                }
                Some(d) => d[row * np + j] / m.powi(k as i32),
            })
            .collect()
    };
    // A linear condition given as a function of (w_k, f_k) is applied by probing it with
    // unit vectors (it is linear and homogeneous).
    let set_row = |a: &mut Mat<f64>,
                   bm: &mut Mat<f64>,
                   target: usize,
                   node: usize,
                   cond: &dyn Fn(&[f64], &[f64]) -> f64| {
        let rows: Vec<Vec<f64>> = (0..4).map(|k| scaled(node, k)).collect();
        let mut wc = [0.0; 4];
        let mut fc = [0.0; 4];
        for k in 0..4 {
            let mut e = [0.0; 4];
            e[k] = 1.0;
            wc[k] = cond(&e, &[0.0; 4]);
            fc[k] = cond(&[0.0; 4], &e);
        }
        for j in 0..dim {
            a[(target, j)] = 0.0;
            bm[(target, j)] = 0.0;
        }
        for j in 0..np {
            a[(target, j)] = (0..4).map(|k| wc[k] * rows[k][j]).sum();
            a[(target, np + j)] = (0..4).map(|k| fc[k] * rows[k][j] * m2).sum();
        }
    };
    // Far field at node 0 (s_b): f̂ = m² f, so the f-conditions act on m² f.
    let yb = b.y(sb);
    let (t, _) = base::stresses(b.force, rb, &yb);
    for (q, target) in [(0usize, np), (1, np + 1), (2, 0), (3, 1)] {
        let cond = move |w: &[f64], f: &[f64]| far_conditions(tau, m, rb, t, w, f)[q];
        set_row(&mut a, &mut bm, target, 0, &cond);
    }
    // Pole at node N (s_a).
    for (q, target) in [(0usize, np - 1), (1, np - 2)] {
        let cw = move |w: &[f64], _f: &[f64]| pole_conditions(m, w)[q];
        set_row(&mut a, &mut bm, target, n, &cw);
        let cf = move |_w: &[f64], f: &[f64]| pole_conditions(m, f)[q];
        set_row(&mut a, &mut bm, np + target, n, &cf);
    }
    // The finite eigenvalues of the pencil: B is non-zero only on the interior rows R of
    // the first equation (and acts on the w-columns of the same nodes), so with X = A⁻¹[:, R]
    // they are λ = 1/μ for the non-zero eigenvalues μ of the standard (|R| × |R|) matrix
    // C = X[R, :] diag(b_R); an eigenvector u of C gives the mode v = X diag(b_R) u.
    let rows: Vec<usize> = (2..np - 2).collect();
    let nr = rows.len();
    let lu = a.partial_piv_lu();
    let mut rhs = Mat::<f64>::zeros(dim, nr);
    for (k, &i) in rows.iter().enumerate() {
        rhs[(i, k)] = 1.0;
    }
    let xm = lu.solve(&rhs);
    let mut c = Mat::<f64>::zeros(nr, nr);
    for (p, &i) in rows.iter().enumerate() {
        for (q, &j) in rows.iter().enumerate() {
            c[(p, q)] = xm[(i, q)] * bm[(j, j)];
        }
    }
    if !(0..nr).all(|p| (0..nr).all(|q| c[(p, q)].is_finite())) {
        return None;
    }
    faer::set_global_parallelism(faer::Par::Seq);
    let ev = c.eigen().ok()?;
    let mu = ev.S();
    let u = ev.U();
    let mode_of = |ib: usize| -> Vec<f64> {
        (0..dim)
            .map(|j| {
                (0..nr)
                    .map(|q| xm[(j, q)] * bm[(rows[q], rows[q])] * u[(q, ib)].re)
                    .sum()
            })
            .collect()
    };
    // The lowest real eigenvalue whose mode does not peak in the outer 5 % (in s) of
    // either end: the collocated fourth-order operator with replaced boundary rows has
    // spurious eigenvalues there (their size grows with N, and they move with N).
    let mut best: Option<(f64, Vec<f64>)> = None;
    for i in 0..nr {
        let z = mu[i];
        let mag = z.re.hypot(z.im);
        if mag == 0.0 || z.im.abs() > 1e-6 * mag {
            continue;
        }
        let lam = 1.0 / z.re;
        if best.as_ref().is_some_and(|(v, _)| lam >= *v) {
            continue;
        }
        let wc = mode_of(i);
        let jmax = (0..np).max_by(|&p, &q| wc[p].abs().total_cmp(&wc[q].abs()))?;
        let frac = (s[jmax] - sa) / (sb - sa);
        if !(0.05..=0.95).contains(&frac) {
            continue;
        }
        let w: Vec<f64> = wc.iter().map(|v| v / wc[jmax]).collect();
        best = Some((lam, w));
    }
    let (lambda, mut w) = best?;
    let f = w.split_off(np);
    Some(DenseEigen { lambda, s, w, f })
}

/// The neutral depth of wavenumber m at τ by the dense method: λ(Δ) is bracketed upward
/// from the depth of `start` (steps of the factor `step`, a base state solved at each Δ by continuation),
/// and its zero found by the Illinois variant of regula falsi to 1e-10 relative.
/// Returns Δ_n, the base state there and the number of dense solves, or `None` when no
/// sign change is found below 3 Δ₀ or a base state or eigenvalue fails.
pub fn dense_neutral(
    start: &BaseState,
    m: f64,
    n: usize,
    step: f64,
) -> Option<(f64, BaseState, usize)> {
    let tol = 1e-9;
    let tau = start.tau;
    let mut count = 1;
    let mut lo = start.clone();
    let mut llo = dense_eigen(&lo, m, n)?.lambda;
    if llo <= 0.0 {
        // Already past the neutral depth: step down.
        let mut hi = lo;
        let mut lhi = llo;
        loop {
            let d = hi.delta / step;
            if d < 0.5 * start.delta {
                return None;
            }
            let b = base::solve_from(&hi, tau, d, tol)?;
            let l = dense_eigen(&b, m, n)?.lambda;
            count += 1;
            if l > 0.0 {
                lo = b;
                llo = l;
                break;
            }
            hi = b;
            lhi = l;
        }
        return illinois(lo, llo, hi, lhi, m, n, count);
    }
    loop {
        let d = lo.delta * step;
        if d > 3.0 * start.delta {
            return None;
        }
        let b = base::solve_from(&lo, tau, d, tol)?;
        let l = dense_eigen(&b, m, n)?.lambda;
        count += 1;
        if l <= 0.0 {
            return illinois(lo, llo, b, l, m, n, count);
        }
        lo = b;
        llo = l;
    }
}

fn illinois(
    mut lo: BaseState,
    mut flo: f64,
    mut hi: BaseState,
    mut fhi: f64,
    m: f64,
    n: usize,
    mut count: usize,
) -> Option<(f64, BaseState, usize)> {
    let mut side = 0;
    let mut last = f64::NAN;
    for _ in 0..60 {
        let d = (lo.delta * fhi - hi.delta * flo) / (fhi - flo);
        if (d - last).abs() < 1e-11 * d {
            let b = base::solve_from(&lo, lo.tau, d, 1e-9)?;
            return Some((d, b, count));
        }
        last = d;
        let from = if (d - lo.delta).abs() < (d - hi.delta).abs() {
            &lo
        } else {
            &hi
        };
        let b = base::solve_from(from, lo.tau, d, 1e-9)?;
        let f = dense_eigen(&b, m, n)?.lambda;
        count += 1;
        if (hi.delta - lo.delta).abs() < 1e-10 * d || f == 0.0 {
            return Some((d, b, count));
        }
        if f > 0.0 {
            lo = b;
            flo = f;
            if side == 1 {
                fhi *= 0.5;
            }
            side = 1;
        } else {
            hi = b;
            fhi = f;
            if side == -1 {
                flo *= 0.5;
            }
            side = -1;
        }
    }
    None
}
