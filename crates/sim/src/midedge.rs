//! The bending quantity of one mid-edge normal, with its gradient in closed form and its
//! Hessian by forward-mode differentiation of that gradient.
//!
//! # The quantity
//! In the notation of [`crate::shell`] (face `x0,x1,x2`, edge `k` opposite `x_k`,
//! `e_k = x_{k+2} − x_{k+1}`, face normal `n`, outward in-plane edge normal `t_k = ê_k × n`),
//! the mid-edge normal `m_k = cos ψ_k n + sin ψ_k t_k` enters the second fundamental form only
//! through `m_k·e_i = sin ψ_k (t_k·e_i)`, `i ≠ k`. The in-plane normal meets the two other
//! edges at the height `h_k = |c|/|e_k|` of the face over edge `k` (`c = (x1−x0)×(x2−x0)`):
//! `t_k·e_{k+2} = h_k = −t_k·e_{k+1}`. So everything is carried by the three scalars
//!
//! `Z_k = h_k sin ψ_k`,  `ψ_k = α_k/2 + θ_k`,
//!
//! and `b11 = 2(Z0 + Z1)`, `b12 = 2 Z0`, `b22 = 2(Z0 + Z2)` (from `b(e_i,e_i) =
//! 2(m_{i+1} − m_{i+2})·e_i = 2(Z_{i+1} + Z_{i+2})`). Here `α_k` is the dihedral angle that
//! turns `n` into the neighbour's normal `n_g` about `ê_k` (`n_g = cos α n + sin α t_k`;
//! `α = 0` on a boundary edge) and `θ_k` the signed edge angle.
//!
//! # Gradient (closed form)
//! * `∂|c|/∂x_i = n × e_i` (the area gradient), `∂|e_k|/∂x_{k+2} = ê_k = −∂|e_k|/∂x_{k+1}`;
//! * for the hinge of edge `k` (`p = x_{k+1}`, `q = x_{k+2}`, `a = x_k`, `b = w_k`): a rigid
//!   turn of a face about the edge moves its opposite vertex along its normal, so
//!   `∂α/∂a = −n/h_a`, `∂α/∂b = −n_g/h_b` (heights of `a`, `b` over the edge), and
//!   translation and rotation invariance give the edge vertices
//!   `∂α/∂p = −(1−s_a) ∂α/∂a − (1−s_b) ∂α/∂b`, `∂α/∂q = −s_a ∂α/∂a − s_b ∂α/∂b` with
//!   `s_v = (v − p)·e/|e|²` (Bridson, Marino & Fedkiw 2003; Wardetzky et al. 2007;
//!   Tamstorf & Grinspun, *Discrete bending forces and their Jacobians*, 2013);
//! * `∇Z = sin ψ ∇h + h cos ψ (∇α/2 + ∇θ)`.
//!
//! # Hessian
//! The gradient formula is written once, generically over [`Real`], and evaluated with
//! first-order [`Dual`]s over the 13 variables: its Jacobian is the Hessian, exact to
//! round-off (symmetrized). Checked against the nested jets of [`crate::element`] and
//! against finite differences in the tests there.

use crate::dual::Dual;
use crate::jet::{v3, Real};

/// Variables of one mid-edge quantity: `[x0, x1, x2, w_k, θ_k]` (13).
pub const NVAR: usize = 13;

/// `Z_k` of edge `k` of the face `x` and its gradient over `[x0, x1, x2, w, θ]` (see the
/// module doc); `w` is the opposite vertex across the edge (absent on a boundary edge, where
/// `α = 0` and the gradient over `w` vanishes), `theta` the signed edge angle.
#[inline]
pub fn z_and_gradient<T: Real>(
    x: [[T; 3]; 3],
    k: usize,
    w: Option<[T; 3]>,
    theta: T,
) -> (T, [T; NVAR]) {
    let one = T::cst(1.0);
    let mut g = [T::cst(0.0); NVAR];
    let c = v3::cross(v3::sub(x[1], x[0]), v3::sub(x[2], x[0]));
    let cn = v3::dot(c, c).sqrt();
    let inv_cn = one / cn;
    let n = [c[0] * inv_cn, c[1] * inv_cn, c[2] * inv_cn];
    let (ip, iq) = ((k + 1) % 3, (k + 2) % 3);
    let (p, q) = (x[ip], x[iq]);
    let e = v3::sub(q, p);
    let el2 = v3::dot(e, e);
    let el = el2.sqrt();
    let inv_el = one / el;
    let h = cn * inv_el;
    // ∇h = ∇|c|/|e| − h ∇|e|/|e|
    for i in 0..3 {
        let dc = v3::cross(n, v3::sub(x[(i + 2) % 3], x[(i + 1) % 3]));
        for d in 0..3 {
            g[3 * i + d] = dc[d] * inv_el;
        }
    }
    let hl = h * inv_el * inv_el;
    for d in 0..3 {
        g[3 * iq + d] = g[3 * iq + d] - e[d] * hl;
        g[3 * ip + d] = g[3 * ip + d] + e[d] * hl;
    }
    let (st, ct) = (theta.sin(), theta.cos());
    let Some(w) = w else {
        // boundary edge: ψ = θ
        let z = h * st;
        let hc = h * ct;
        for v in g.iter_mut().take(9) {
            *v = *v * st;
        }
        g[12] = hc;
        return (z, g);
    };
    let cg = v3::cross(v3::sub(p, q), v3::sub(w, q));
    let cgn = v3::dot(cg, cg).sqrt();
    let inv_cgn = one / cgn;
    let ng = [cg[0] * inv_cgn, cg[1] * inv_cgn, cg[2] * inv_cgn];
    let tk = v3::cross(e, n);
    let ca = v3::dot(ng, n);
    let sa = v3::dot(ng, tk) * inv_el;
    let c2 = ((ca + 1.0) * 0.5).sqrt();
    let s2 = sa / (c2 * 2.0);
    let su = s2 * ct + c2 * st;
    let cu = c2 * ct - s2 * st;
    let z = h * su;
    let hc = h * cu;
    for v in g.iter_mut().take(9) {
        *v = *v * su;
    }
    // ∇α/2 times h cos ψ
    let fa = -(el * inv_cn) * hc * 0.5; // coefficient of n in ∂α/∂a
    let fb = -(el * inv_cgn) * hc * 0.5; // coefficient of n_g in ∂α/∂b
    let inv_el2 = inv_el * inv_el;
    let sa_ = v3::dot(v3::sub(x[k], p), e) * inv_el2;
    let sb_ = v3::dot(v3::sub(w, p), e) * inv_el2;
    for d in 0..3 {
        let ga = n[d] * fa;
        let gb = ng[d] * fb;
        g[3 * k + d] = g[3 * k + d] + ga;
        g[9 + d] = gb;
        g[3 * ip + d] = g[3 * ip + d] - ga * (one - sa_) - gb * (one - sb_);
        g[3 * iq + d] = g[3 * iq + d] - ga * sa_ - gb * sb_;
    }
    g[12] = hc;
    (z, g)
}

/// `Z_k`, its gradient and its Hessian over `[x0, x1, x2, w, θ]` (the entries of `w` are zero
/// on a boundary edge).
pub fn z_derivatives(
    x: &[[f64; 3]; 3],
    k: usize,
    w: Option<[f64; 3]>,
    theta: f64,
) -> (f64, [f64; NVAR], [[f64; NVAR]; NVAR]) {
    type D = Dual<NVAR>;
    let xd: [[D; 3]; 3] =
        std::array::from_fn(|a| std::array::from_fn(|c| D::var(x[a][c], 3 * a + c, 1.0)));
    let wd = w.map(|w| std::array::from_fn(|c| D::var(w[c], 9 + c, 1.0)));
    let (z, gd) = z_and_gradient(xd, k, wd, D::var(theta, 12, 1.0));
    let g: [f64; NVAR] = std::array::from_fn(|a| gd[a].v);
    let mut h = [[0.0; NVAR]; NVAR];
    for a in 0..NVAR {
        h[a][a] = gd[a].g[a];
        for b in 0..a {
            let s = 0.5 * (gd[a].g[b] + gd[b].g[a]);
            h[a][b] = s;
            h[b][a] = s;
        }
    }
    (z.v, g, h)
}
