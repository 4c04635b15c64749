//! Three-stage Lobatto IIIA collocation: residuals and their Jacobian.
//!
//! On a mesh `x_0 < … < x_{m-1}` with `h_i = x_{i+1} - x_i` the C¹ cubic through
//! `(y_i, f_i)` and `(y_{i+1}, f_{i+1})` is required to satisfy the ODE at the interval's
//! midpoint as well (Kierzenka & Shampine 2001; scipy's `_bvp.py`):
//!
//! ```text
//!   y_{i+½} = (y_i + y_{i+1}) / 2 - h_i (f_{i+1} - f_i) / 8
//!   r_i     = y_{i+1} - y_i - h_i (f_i + 4 f(x_{i+½}, y_{i+½}) + f_{i+1}) / 6 = 0
//! ```
//!
//! (Simpson's rule for `∫ y'`). The blocks of the Jacobian of `r_i`, with `J = ∂f/∂y`:
//!
//! ```text
//!   ∂r_i/∂y_i     = -I - h/6 (J_i     + 2 J_{i+½} + h/2 J_{i+½} J_i)
//!   ∂r_i/∂y_{i+1} =  I - h/6 (J_{i+1} + 2 J_{i+½} - h/2 J_{i+½} J_{i+1})
//!   ∂r_i/∂p       =   -h/6 (Jp_i + Jp_{i+1} + 4 Jp_{i+½} - h/2 J_{i+½} (Jp_{i+1} - Jp_i))
//! ```
//!
//! The singular term is folded into `f` here: `F(x, y, p) = f + S y / (x - a)` for `x > a`
//! and `F(a, y, p) = (I - S)^{-1} f(a, y, p)`.
//!
//! Arrays are node-major: `y[i * n + j]` is component `j` at node `i`.

use crate::problem::BvpProblem;

/// The right-hand side with the singular term folded in, and its Jacobians.
pub struct Rhs<'a, P: BvpProblem + ?Sized> {
    pub problem: &'a P,
    pub n: usize,
    pub k: usize,
    pub a: f64,
    /// `S`, row-major, if given.
    pub s: Option<Vec<f64>>,
    /// `D = (I - S)^{-1}`, row-major, if `S` is given.
    pub d: Option<Vec<f64>>,
    pub analytic_jacobian: bool,
    pub fevals: std::cell::Cell<usize>,
    pub jevals: std::cell::Cell<usize>,
    /// Work arrays of the difference Jacobian, and of the singular term at `x = a`.
    fd_work: std::cell::RefCell<(Vec<f64>, Vec<f64>)>,
    singular_work: std::cell::RefCell<Vec<f64>>,
}

impl<'a, P: BvpProblem + ?Sized> Rhs<'a, P> {
    pub fn new(problem: &'a P, a: f64, s: Option<Vec<f64>>, d: Option<Vec<f64>>) -> Self {
        let n = problem.dimension();
        let k = problem.parameters();
        // Probe once whether an analytic Jacobian is supplied.
        let mut dfdy = vec![0.0; n * n];
        let mut dfdp = vec![0.0; n * k];
        let y = vec![0.0; n];
        let p = vec![0.0; k];
        let analytic_jacobian = problem.rhs_jacobian(a, &y, &p, &mut dfdy, &mut dfdp);
        Rhs {
            problem,
            n,
            k,
            a,
            s,
            d,
            analytic_jacobian,
            fevals: std::cell::Cell::new(0),
            fd_work: std::cell::RefCell::new((vec![0.0; n.max(k)], vec![0.0; n])),
            singular_work: std::cell::RefCell::new(vec![0.0; n]),
            jevals: std::cell::Cell::new(0),
        }
    }

    /// `F(x, y, p)` into `out`.
    pub fn eval(&self, x: f64, y: &[f64], p: &[f64], out: &mut [f64]) {
        let n = self.n;
        self.fevals.set(self.fevals.get() + 1);
        self.problem.rhs(x, y, p, out);
        if let (Some(s), Some(d)) = (&self.s, &self.d) {
            if x == self.a {
                let mut f = self.singular_work.borrow_mut();
                f.copy_from_slice(out);
                for r in 0..n {
                    out[r] = (0..n).map(|c| d[r * n + c] * f[c]).sum();
                }
            } else {
                let inv = 1.0 / (x - self.a);
                for r in 0..n {
                    let sy: f64 = (0..n).map(|c| s[r * n + c] * y[c]).sum();
                    out[r] += sy * inv;
                }
            }
        }
    }

    /// `∂F/∂y` and `∂F/∂p` at `(x, y)`, where `f0 = F(x, y, p)` is already known.
    pub fn jacobian(
        &self,
        x: f64,
        y: &[f64],
        p: &[f64],
        f0: &[f64],
        dfdy: &mut [f64],
        dfdp: &mut [f64],
    ) {
        let (n, k) = (self.n, self.k);
        self.jevals.set(self.jevals.get() + 1);
        let analytic = self.analytic_jacobian && self.problem.rhs_jacobian(x, y, p, dfdy, dfdp);
        if analytic {
            if let (Some(s), Some(d)) = (&self.s, &self.d) {
                if x == self.a {
                    left_multiply(d, dfdy, n, n);
                    left_multiply(d, dfdp, n, k);
                } else {
                    let inv = 1.0 / (x - self.a);
                    for (v, sv) in dfdy.iter_mut().zip(s) {
                        *v += sv * inv;
                    }
                }
            }
            return;
        }
        // Forward differences of the full F (the singular part included), as scipy does.
        let (mut yy, mut f1) = std::mem::take(&mut *self.fd_work.borrow_mut());
        yy.clear();
        yy.extend_from_slice(y);
        f1.resize(n, 0.0);
        for c in 0..n {
            let h = f64::EPSILON.sqrt() * (1.0 + y[c].abs());
            yy[c] = y[c] + h;
            let h = yy[c] - y[c];
            self.eval(x, &yy, p, &mut f1);
            for r in 0..n {
                dfdy[r * n + c] = (f1[r] - f0[r]) / h;
            }
            yy[c] = y[c];
        }
        // The parameters are perturbed in `yy`, free again.
        let pp = &mut yy;
        pp.clear();
        pp.extend_from_slice(p);
        for c in 0..k {
            let h = f64::EPSILON.sqrt() * (1.0 + p[c].abs());
            pp[c] = p[c] + h;
            let h = pp[c] - p[c];
            self.eval(x, y, pp, &mut f1);
            for r in 0..n {
                dfdp[r * k + c] = (f1[r] - f0[r]) / h;
            }
            pp[c] = p[c];
        }
        *self.fd_work.borrow_mut() = (yy, f1);
    }
}

/// `B ← A B` for square `A` (`n × n`) and `B` (`n × cols`).
fn left_multiply(a: &[f64], b: &mut [f64], n: usize, cols: usize) {
    let old = b.to_vec();
    for r in 0..n {
        for c in 0..cols {
            b[r * cols + c] = (0..n).map(|q| a[r * n + q] * old[q * cols + c]).sum();
        }
    }
}

/// Residuals and intermediate values of the collocation system at one iterate.
#[derive(Debug, Clone, Default)]
pub struct Collocation {
    /// `F` at the nodes, `m × n`.
    pub f: Vec<f64>,
    /// `y` and `F` at the midpoints, `(m-1) × n`.
    pub y_mid: Vec<f64>,
    pub f_mid: Vec<f64>,
    /// Collocation residuals `r_i`, `(m-1) × n`.
    pub res: Vec<f64>,
    /// Sixth-order method only: the stages at `h/4` and `3h/4`, `(m-1) × 2 × n`.
    pub y_q: Vec<f64>,
    pub f_q: Vec<f64>,
}

/// Evaluate the collocation residuals.
pub fn residuals<P: BvpProblem + ?Sized>(
    rhs: &Rhs<'_, P>,
    x: &[f64],
    y: &[f64],
    p: &[f64],
) -> Collocation {
    let mut col = Collocation {
        f: vec![],
        y_mid: vec![],
        f_mid: vec![],
        res: vec![],
        y_q: vec![],
        f_q: vec![],
    };
    residuals_into(rhs, x, y, p, &mut col);
    col
}

/// Evaluate the collocation residuals into `col`, reusing its storage.
pub fn residuals_into<P: BvpProblem + ?Sized>(
    rhs: &Rhs<'_, P>,
    x: &[f64],
    y: &[f64],
    p: &[f64],
    col: &mut Collocation,
) {
    let n = rhs.n;
    let m = x.len();
    col.f.resize(m * n, 0.0);
    col.y_mid.resize((m - 1) * n, 0.0);
    col.f_mid.resize((m - 1) * n, 0.0);
    col.res.resize((m - 1) * n, 0.0);
    let Collocation {
        f,
        y_mid,
        f_mid,
        res,
        ..
    } = col;
    for i in 0..m {
        rhs.eval(x[i], &y[i * n..(i + 1) * n], p, &mut f[i * n..(i + 1) * n]);
    }
    for i in 0..m - 1 {
        let h = x[i + 1] - x[i];
        for j in 0..n {
            y_mid[i * n + j] = 0.5 * (y[i * n + j] + y[(i + 1) * n + j])
                - 0.125 * h * (f[(i + 1) * n + j] - f[i * n + j]);
        }
        let xm = x[i] + 0.5 * h;
        rhs.eval(
            xm,
            &y_mid[i * n..(i + 1) * n],
            p,
            &mut f_mid[i * n..(i + 1) * n],
        );
        for j in 0..n {
            res[i * n + j] = y[(i + 1) * n + j]
                - y[i * n + j]
                - h / 6.0 * (f[i * n + j] + f[(i + 1) * n + j] + 4.0 * f_mid[i * n + j]);
        }
    }
}

/// Work arrays of [`jacobian_blocks`], kept between calls.
#[derive(Debug, Default)]
pub struct JacobianWork {
    jy: Vec<f64>,
    jp: Vec<f64>,
    jym: Vec<f64>,
    jpm: Vec<f64>,
    prod: Vec<f64>,
    diff: Vec<f64>,
    md: Vec<f64>,
}

/// Fill the collocation blocks `A_i`, `C_i`, `P_i` of `jac` (see the module documentation).
pub fn jacobian_blocks<P: BvpProblem + ?Sized>(
    rhs: &Rhs<'_, P>,
    x: &[f64],
    y: &[f64],
    p: &[f64],
    col: &Collocation,
    jac: &mut crate::almost_block_diagonal::BlockJacobian,
    work: &mut JacobianWork,
) {
    let (n, k) = (rhs.n, rhs.k);
    let m = x.len();
    let JacobianWork {
        jy,
        jp,
        jym,
        jpm,
        prod,
        diff,
        md,
    } = work;
    jy.resize(m * n * n, 0.0);
    jp.resize(m * n * k, 0.0);
    jym.resize(n * n, 0.0);
    jpm.resize(n * k, 0.0);
    prod.resize(n * n, 0.0);
    diff.resize(n * k, 0.0);
    md.resize(n * k, 0.0);
    for i in 0..m {
        rhs.jacobian(
            x[i],
            &y[i * n..(i + 1) * n],
            p,
            &col.f[i * n..(i + 1) * n],
            &mut jy[i * n * n..(i + 1) * n * n],
            &mut jp[i * n * k..(i + 1) * n * k],
        );
    }
    for i in 0..m - 1 {
        let h = x[i + 1] - x[i];
        let xm = x[i] + 0.5 * h;
        rhs.jacobian(
            xm,
            &col.y_mid[i * n..(i + 1) * n],
            p,
            &col.f_mid[i * n..(i + 1) * n],
            jym,
            jpm,
        );
        let ji = &jy[i * n * n..(i + 1) * n * n];
        let jn = &jy[(i + 1) * n * n..(i + 2) * n * n];
        let a = &mut jac.a[i * n * n..(i + 1) * n * n];
        // A_i = -I - h/6 (J_i + 2 J_mid + h/2 J_mid J_i)
        matmul(jym, ji, prod, n, n, n);
        for r in 0..n {
            for c in 0..n {
                let idx = r * n + c;
                a[idx] = -h / 6.0 * (ji[idx] + 2.0 * jym[idx] + 0.5 * h * prod[idx]);
            }
            a[r * n + r] -= 1.0;
        }
        let cblk = &mut jac.c[i * n * n..(i + 1) * n * n];
        matmul(jym, jn, prod, n, n, n);
        for r in 0..n {
            for c in 0..n {
                let idx = r * n + c;
                cblk[idx] = -h / 6.0 * (jn[idx] + 2.0 * jym[idx] - 0.5 * h * prod[idx]);
            }
            cblk[r * n + r] += 1.0;
        }
        if k > 0 {
            let jpi = &jp[i * n * k..(i + 1) * n * k];
            let jpn = &jp[(i + 1) * n * k..(i + 2) * n * k];
            for (d, (a, b)) in diff.iter_mut().zip(jpn.iter().zip(jpi.iter())) {
                *d = a - b;
            }
            matmul(jym, diff, md, n, n, k);
            let pblk = &mut jac.p[i * n * k..(i + 1) * n * k];
            for idx in 0..n * k {
                pblk[idx] = -h / 6.0 * (jpi[idx] + jpn[idx] + 4.0 * jpm[idx] - 0.5 * h * md[idx]);
            }
        }
    }
}

/// `C = A B` for square `N × N` blocks, with the sizes known at compile time (unrolled).
fn matmul_square<const N: usize>(a: &[f64], b: &[f64], out: &mut [f64]) {
    let (a, b, out) = (&a[..N * N], &b[..N * N], &mut out[..N * N]);
    for i in 0..N {
        for j in 0..N {
            let mut s = 0.0;
            for l in 0..N {
                s += a[i * N + l] * b[l * N + j];
            }
            out[i * N + j] = s;
        }
    }
}

/// `C = A B`, with `A` `r × q` and `B` `q × c`, row-major; small square blocks by unrolled
/// kernels, others with the zeros of `A` skipped (the Jacobians of large systems are often
/// sparse).
pub(crate) fn matmul(a: &[f64], b: &[f64], out: &mut [f64], r: usize, q: usize, c: usize) {
    if r == q && q == c {
        match r {
            1 => return out[0] = a[0] * b[0],
            2 => return matmul_square::<2>(a, b, out),
            3 => return matmul_square::<3>(a, b, out),
            4 => return matmul_square::<4>(a, b, out),
            _ => {}
        }
    }
    out[..r * c].iter_mut().for_each(|v| *v = 0.0);
    for i in 0..r {
        let row = &mut out[i * c..(i + 1) * c];
        for l in 0..q {
            let ail = a[i * q + l];
            if ail != 0.0 {
                for (o, bv) in row.iter_mut().zip(&b[l * c..(l + 1) * c]) {
                    *o += ail * bv;
                }
            }
        }
    }
}

/// Boundary residuals and their Jacobian blocks.
pub struct Boundary<'a, P: BvpProblem + ?Sized> {
    pub problem: &'a P,
    pub n: usize,
    pub k: usize,
    pub analytic: bool,
}

impl<'a, P: BvpProblem + ?Sized> Boundary<'a, P> {
    pub fn new(problem: &'a P) -> Self {
        let n = problem.dimension();
        let k = problem.parameters();
        let z = vec![0.0; n];
        let pz = vec![0.0; k];
        let mut a = vec![0.0; (n + k) * n];
        let mut b = vec![0.0; (n + k) * n];
        let mut c = vec![0.0; (n + k) * k];
        let analytic = problem.bc_jacobian(&z, &z, &pz, &mut a, &mut b, &mut c);
        Boundary {
            problem,
            n,
            k,
            analytic,
        }
    }

    pub fn eval(&self, ya: &[f64], yb: &[f64], p: &[f64]) -> Vec<f64> {
        let mut g = vec![0.0; self.n + self.k];
        self.problem.bc(ya, yb, p, &mut g);
        g
    }

    /// The boundary residuals into `g` (length `n + k`).
    pub fn eval_into(&self, ya: &[f64], yb: &[f64], p: &[f64], g: &mut [f64]) {
        self.problem.bc(ya, yb, p, g);
    }

    pub fn jacobian(
        &self,
        ya: &[f64],
        yb: &[f64],
        p: &[f64],
        g0: &[f64],
        jac: &mut crate::almost_block_diagonal::BlockJacobian,
    ) {
        let (n, k) = (self.n, self.k);
        let nb = n + k;
        if self.analytic
            && self
                .problem
                .bc_jacobian(ya, yb, p, &mut jac.ba, &mut jac.bb, &mut jac.bp)
        {
            return;
        }
        let mut v = ya.to_vec();
        for c in 0..n {
            let h = f64::EPSILON.sqrt() * (1.0 + ya[c].abs());
            v[c] = ya[c] + h;
            let h = v[c] - ya[c];
            let g = self.eval(&v, yb, p);
            for r in 0..nb {
                jac.ba[r * n + c] = (g[r] - g0[r]) / h;
            }
            v[c] = ya[c];
        }
        let mut v = yb.to_vec();
        for c in 0..n {
            let h = f64::EPSILON.sqrt() * (1.0 + yb[c].abs());
            v[c] = yb[c] + h;
            let h = v[c] - yb[c];
            let g = self.eval(ya, &v, p);
            for r in 0..nb {
                jac.bb[r * n + c] = (g[r] - g0[r]) / h;
            }
            v[c] = yb[c];
        }
        let mut v = p.to_vec();
        for c in 0..k {
            let h = f64::EPSILON.sqrt() * (1.0 + p[c].abs());
            v[c] = p[c] + h;
            let h = v[c] - p[c];
            let g = self.eval(ya, yb, &v);
            for r in 0..nb {
                jac.bp[r * k + c] = (g[r] - g0[r]) / h;
            }
            v[c] = p[c];
        }
    }
}

/// Inverse of a small dense matrix by Gauss–Jordan with partial pivoting.
pub(crate) fn invert(a: &[f64], n: usize) -> Option<Vec<f64>> {
    let mut m = a.to_vec();
    let mut inv = vec![0.0; n * n];
    for i in 0..n {
        inv[i * n + i] = 1.0;
    }
    for col in 0..n {
        let piv =
            (col..n).max_by(|&r, &q| m[r * n + col].abs().total_cmp(&m[q * n + col].abs()))?;
        if m[piv * n + col].abs() < 1e-14 {
            return None;
        }
        for c in 0..n {
            m.swap(col * n + c, piv * n + c);
            inv.swap(col * n + c, piv * n + c);
        }
        let d = m[col * n + col];
        for c in 0..n {
            m[col * n + c] /= d;
            inv[col * n + c] /= d;
        }
        for r in 0..n {
            if r != col {
                let f = m[r * n + col];
                if f != 0.0 {
                    for c in 0..n {
                        m[r * n + c] -= f * m[col * n + c];
                        inv[r * n + c] -= f * inv[col * n + c];
                    }
                }
            }
        }
    }
    Some(inv)
}
