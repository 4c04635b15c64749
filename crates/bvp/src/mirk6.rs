//! The sixth-order mono-implicit Runge–Kutta (MIRK) method of Cash & Singhal (1982), as in
//! BVP_SOLVER (Shampine, Muir & Xu 2006): residuals, their Jacobian, a C¹ interpolant of
//! sixth order and the residual (defect) estimate.
//!
//! # The method
//!
//! On `[x_i, x_{i+1}]`, `h = x_{i+1} − x_i`, with `K_1 = F(x_i, y_i)` and
//! `K_2 = F(x_{i+1}, y_{i+1})` (shared with the neighbouring intervals), three stages are
//! explicit in `y_i`, `y_{i+1}`:
//!
//! ```text
//!   y_3 = 27/32 y_i +  5/32 y_{i+1} + h (9/64 K_1 − 3/64 K_2),        K_3 = F(x_i + h/4,  y_3)
//!   y_4 =  5/32 y_i + 27/32 y_{i+1} + h (3/64 K_1 − 9/64 K_2),        K_4 = F(x_i + 3h/4, y_4)
//!   y_5 = (y_i + y_{i+1})/2 + h (−5/24 K_1 + 5/24 K_2 + 2/3 K_3 − 2/3 K_4),  K_5 = F(x_i + h/2, y_5)
//!   r_i = y_{i+1} − y_i − h (7/90 (K_1 + K_2) + 16/45 (K_3 + K_4) + 2/15 K_5) = 0
//! ```
//!
//! (`y_3`, `y_4` are the cubic Hermite values at `h/4`, `3h/4`; the weights are Boole's
//! rule). Local error `O(h⁷)`, global `O(h⁶)` at the nodes.
//!
//! # Jacobian
//!
//! With `J_s = ∂F/∂y` at stage `s`, the stage derivatives follow by the chain rule, e.g. for
//! `y_i`: `D_3 = J_3 (27/32 I + 9h/64 J_1)`, `D_4 = J_4 (5/32 I + 3h/64 J_1)`,
//! `D_5 = J_5 (½ I + h(−5/24 J_1 + 2/3 D_3 − 2/3 D_4))`, and
//! `∂r_i/∂y_i = −I − h (7/90 J_1 + 16/45 (D_3 + D_4) + 2/15 D_5)`; likewise for `y_{i+1}`
//! (`J_2`, `v ↔ 1 − v`, signs of the `K_2` coefficients) and for `p`.
//!
//! # Interpolant and defect
//!
//! The stages alone give a quartic for `y'` whose values are only `O(h⁴)` accurate between
//! the nodes (stage order 3). One correction pass makes it sixth order: the quintic
//! `u(s) = y_i + h Σ K_j W_j(s)` (`W_j = ∫₀ˢ L_j`, `L_j` the Lagrange basis on
//! `s = 0, ¼, ½, ¾, 1`) is `O(h⁵)` accurate at `s = ¼, ½, ¾`; `g_c = F(x_i + c h, u(c))` are
//! then `O(h⁵)`, and `u₂(s) = y_i + h Σ g_j W_j(s)` is `O(h⁶)` on the whole interval. Its
//! end value misses `y_{i+1}` by `δ = O(h⁶)`, removed by `− δ (3s² − 2s³)`, which keeps the
//! end slopes `K_1`, `K_2`: the interpolant is C¹, `O(h⁶)` in `y` and `O(h⁵)` in `y'`. The
//! residual controlled is its defect `u' − F(x, u)` relative to `1 + |F|`, RMS over the
//! interval by 5-point Lobatto quadrature (zero at the ends), `O(h⁵)`.

use crate::collocation::{matmul, Collocation, Rhs};
use crate::problem::BvpProblem;
use crate::Interpolant;

const V3: f64 = 5.0 / 32.0;
const V4: f64 = 27.0 / 32.0;
const X31: f64 = 9.0 / 64.0;
const X32: f64 = -3.0 / 64.0;
const X41: f64 = 3.0 / 64.0;
const X42: f64 = -9.0 / 64.0;
const X51: f64 = -5.0 / 24.0;
const X52: f64 = 5.0 / 24.0;
const X53: f64 = 2.0 / 3.0;
const X54: f64 = -2.0 / 3.0;
const B12: f64 = 7.0 / 90.0;
const B34: f64 = 16.0 / 45.0;
const B5: f64 = 2.0 / 15.0;

/// Ascending coefficients of `L_j(s)`, the Lagrange basis on `s = 0, ¼, ½, ¾, 1`.
const L: [[f64; 5]; 5] = [
    [1.0, -25.0 / 3.0, 70.0 / 3.0, -80.0 / 3.0, 32.0 / 3.0],
    [0.0, 16.0, -208.0 / 3.0, 96.0, -128.0 / 3.0],
    [0.0, -12.0, 76.0, -128.0, 64.0],
    [0.0, 16.0 / 3.0, -112.0 / 3.0, 224.0 / 3.0, -128.0 / 3.0],
    [0.0, -1.0, 22.0 / 3.0, -16.0, 32.0 / 3.0],
];

/// `W_j(c) = ∫₀ᶜ L_j` at `c = ¼, ½, ¾`.
const W_AT: [[f64; 5]; 3] = [
    [
        251.0 / 2880.0,
        323.0 / 1440.0,
        -11.0 / 120.0,
        53.0 / 1440.0,
        -19.0 / 2880.0,
    ],
    [
        29.0 / 360.0,
        31.0 / 90.0,
        1.0 / 15.0,
        1.0 / 90.0,
        -1.0 / 360.0,
    ],
    [
        27.0 / 320.0,
        51.0 / 160.0,
        9.0 / 40.0,
        21.0 / 160.0,
        -3.0 / 320.0,
    ],
];

/// Boole's weights, `W_j(1)`.
const BOOLE: [f64; 5] = [B12, B34, B5, B34, B12];

/// `(L_j(s), W_j(s))` for the five basis functions.
fn basis(s: f64) -> ([f64; 5], [f64; 5]) {
    let mut l = [0.0; 5];
    let mut w = [0.0; 5];
    for j in 0..5 {
        let c = &L[j];
        l[j] = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * c[4])));
        w[j] = s * (c[0] + s * (c[1] / 2.0 + s * (c[2] / 3.0 + s * (c[3] / 4.0 + s * c[4] / 5.0))));
    }
    (l, w)
}

/// The collocation residuals; `col.y_q`/`col.f_q` receive `(y_3, y_4)`/`(K_3, K_4)` and
/// `col.y_mid`/`col.f_mid` the midpoint stage `y_5`/`K_5`.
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
    col.y_q.resize((m - 1) * 2 * n, 0.0);
    col.f_q.resize((m - 1) * 2 * n, 0.0);
    col.res.resize((m - 1) * n, 0.0);
    for i in 0..m {
        rhs.eval(
            x[i],
            &y[i * n..(i + 1) * n],
            p,
            &mut col.f[i * n..(i + 1) * n],
        );
    }
    for i in 0..m - 1 {
        let h = x[i + 1] - x[i];
        let (yi, yn) = (&y[i * n..(i + 1) * n], &y[(i + 1) * n..(i + 2) * n]);
        let (fi, fn_) = (&col.f[i * n..(i + 1) * n], &col.f[(i + 1) * n..(i + 2) * n]);
        let (y3, y4) = col.y_q[2 * i * n..2 * (i + 1) * n].split_at_mut(n);
        for j in 0..n {
            y3[j] = (1.0 - V3) * yi[j] + V3 * yn[j] + h * (X31 * fi[j] + X32 * fn_[j]);
            y4[j] = (1.0 - V4) * yi[j] + V4 * yn[j] + h * (X41 * fi[j] + X42 * fn_[j]);
        }
        let (f3, f4) = col.f_q[2 * i * n..2 * (i + 1) * n].split_at_mut(n);
        rhs.eval(x[i] + 0.25 * h, y3, p, f3);
        rhs.eval(x[i] + 0.75 * h, y4, p, f4);
        let y5 = &mut col.y_mid[i * n..(i + 1) * n];
        for j in 0..n {
            y5[j] = 0.5 * (yi[j] + yn[j])
                + h * (X51 * fi[j] + X52 * fn_[j] + X53 * f3[j] + X54 * f4[j]);
        }
        let f5 = &mut col.f_mid[i * n..(i + 1) * n];
        rhs.eval(x[i] + 0.5 * h, y5, p, f5);
        let r = &mut col.res[i * n..(i + 1) * n];
        for j in 0..n {
            r[j] =
                yn[j] - yi[j] - h * (B12 * (fi[j] + fn_[j]) + B34 * (f3[j] + f4[j]) + B5 * f5[j]);
        }
    }
}

/// Work arrays of [`jacobian_blocks`], kept between calls.
#[derive(Default)]
pub struct JacobianWork {
    jy: Vec<f64>,
    jp: Vec<f64>,
    stage: [Vec<f64>; 3],
    stage_p: [Vec<f64>; 3],
    d3: Vec<f64>,
    d4: Vec<f64>,
    d5: Vec<f64>,
    mix: Vec<f64>,
    prod: Vec<f64>,
    pp: [Vec<f64>; 3],
    pmix: Vec<f64>,
}

/// Fill the blocks `A_i`, `C_i`, `P_i` of `jac` (module documentation, "Jacobian").
pub fn jacobian_blocks<P: BvpProblem + ?Sized>(
    rhs: &Rhs<'_, P>,
    x: &[f64],
    y: &[f64],
    p: &[f64],
    col: &Collocation,
    jac: &mut crate::almost_block_diagonal::BlockJacobian,
    w: &mut JacobianWork,
) {
    let (n, k) = (rhs.n, rhs.k);
    let m = x.len();
    let nn = n * n;
    w.jy.resize(m * nn, 0.0);
    w.jp.resize(m * n * k, 0.0);
    for v in w
        .stage
        .iter_mut()
        .chain([&mut w.d3, &mut w.d4, &mut w.d5, &mut w.mix, &mut w.prod])
    {
        v.resize(nn, 0.0);
    }
    for v in w.stage_p.iter_mut().chain(w.pp.iter_mut()) {
        v.resize(n * k, 0.0);
    }
    w.pmix.resize(n * k, 0.0);
    for i in 0..m {
        rhs.jacobian(
            x[i],
            &y[i * n..(i + 1) * n],
            p,
            &col.f[i * n..(i + 1) * n],
            &mut w.jy[i * nn..(i + 1) * nn],
            &mut w.jp[i * n * k..(i + 1) * n * k],
        );
    }
    for i in 0..m - 1 {
        let h = x[i + 1] - x[i];
        let xs = [x[i] + 0.25 * h, x[i] + 0.75 * h, x[i] + 0.5 * h];
        let ys = [
            &col.y_q[2 * i * n..(2 * i + 1) * n],
            &col.y_q[(2 * i + 1) * n..(2 * i + 2) * n],
            &col.y_mid[i * n..(i + 1) * n],
        ];
        let fs = [
            &col.f_q[2 * i * n..(2 * i + 1) * n],
            &col.f_q[(2 * i + 1) * n..(2 * i + 2) * n],
            &col.f_mid[i * n..(i + 1) * n],
        ];
        for s in 0..3 {
            rhs.jacobian(xs[s], ys[s], p, fs[s], &mut w.stage[s], &mut w.stage_p[s]);
        }
        let [j3, j4, j5] = &w.stage;
        // Left block: the end node is x_i (coefficients of K_1), then the right block.
        for side in 0..2 {
            let (je, cv3, cv4, cx3, cx4, cx5, sign) = if side == 0 {
                (
                    &w.jy[i * nn..(i + 1) * nn],
                    1.0 - V3,
                    1.0 - V4,
                    X31,
                    X41,
                    X51,
                    -1.0,
                )
            } else {
                (
                    &w.jy[(i + 1) * nn..(i + 2) * nn],
                    V3,
                    V4,
                    X32,
                    X42,
                    X52,
                    1.0,
                )
            };
            // D_3 = J_3 (cv3 I + h cx3 J_e), D_4 likewise.
            matmul(j3, je, &mut w.prod, n, n, n);
            for q in 0..nn {
                w.d3[q] = cv3 * j3[q] + h * cx3 * w.prod[q];
            }
            matmul(j4, je, &mut w.prod, n, n, n);
            for q in 0..nn {
                w.d4[q] = cv4 * j4[q] + h * cx4 * w.prod[q];
            }
            // D_5 = J_5 (½ I + h (cx5 J_e + X53 D_3 + X54 D_4)).
            for q in 0..nn {
                w.mix[q] = h * (cx5 * je[q] + X53 * w.d3[q] + X54 * w.d4[q]);
            }
            for r in 0..n {
                w.mix[r * n + r] += 0.5;
            }
            matmul(j5, &w.mix, &mut w.d5, n, n, n);
            let blk = if side == 0 {
                &mut jac.a[i * nn..(i + 1) * nn]
            } else {
                &mut jac.c[i * nn..(i + 1) * nn]
            };
            for q in 0..nn {
                blk[q] = -h * (B12 * je[q] + B34 * (w.d3[q] + w.d4[q]) + B5 * w.d5[q]);
            }
            for r in 0..n {
                blk[r * n + r] += sign;
            }
        }
        if k > 0 {
            let p1 = &w.jp[i * n * k..(i + 1) * n * k];
            let p2 = &w.jp[(i + 1) * n * k..(i + 2) * n * k];
            let [pp3, pp4, pp5] = &mut w.pp;
            for q in 0..n * k {
                w.pmix[q] = h * (X31 * p1[q] + X32 * p2[q]);
            }
            matmul(j3, &w.pmix, pp3, n, n, k);
            for q in 0..n * k {
                pp3[q] += w.stage_p[0][q];
                w.pmix[q] = h * (X41 * p1[q] + X42 * p2[q]);
            }
            matmul(j4, &w.pmix, pp4, n, n, k);
            for q in 0..n * k {
                pp4[q] += w.stage_p[1][q];
                w.pmix[q] = h * (X51 * p1[q] + X52 * p2[q] + X53 * pp3[q] + X54 * pp4[q]);
            }
            matmul(j5, &w.pmix, pp5, n, n, k);
            let blk = &mut jac.p[i * n * k..(i + 1) * n * k];
            for q in 0..n * k {
                let p5 = pp5[q] + w.stage_p[2][q];
                blk[q] = -h * (B12 * (p1[q] + p2[q]) + B34 * (pp3[q] + pp4[q]) + B5 * p5);
            }
        }
    }
}

/// The sixth-order interpolant of the collocation solution (module documentation): for
/// each interval, `g` at `s = ¼, ½, ¾` and the end mismatch `δ` (`4n` numbers).
pub fn interpolant<P: BvpProblem + ?Sized>(
    rhs: &Rhs<'_, P>,
    x: &[f64],
    y: &[f64],
    p: &[f64],
    col: &Collocation,
) -> Interpolant {
    let n = rhs.n;
    let m = x.len();
    let mut interior = vec![0.0; (m - 1) * 4 * n];
    let mut u = vec![0.0; n];
    for i in 0..m - 1 {
        let h = x[i + 1] - x[i];
        let yi = &y[i * n..(i + 1) * n];
        let k = [
            &col.f[i * n..(i + 1) * n],
            &col.f_q[2 * i * n..(2 * i + 1) * n],
            &col.f_mid[i * n..(i + 1) * n],
            &col.f_q[(2 * i + 1) * n..(2 * i + 2) * n],
            &col.f[(i + 1) * n..(i + 2) * n],
        ];
        let out = &mut interior[i * 4 * n..(i + 1) * 4 * n];
        for (c, wc) in W_AT.iter().enumerate() {
            for j in 0..n {
                u[j] = yi[j] + h * (0..5).map(|b| wc[b] * k[b][j]).sum::<f64>();
            }
            let xc = x[i] + 0.25 * (c + 1) as f64 * h;
            rhs.eval(xc, &u, p, &mut out[c * n..(c + 1) * n]);
        }
        for j in 0..n {
            let g = [k[0][j], out[j], out[n + j], out[2 * n + j], k[4][j]];
            let end = yi[j] + h * (0..5).map(|b| BOOLE[b] * g[b]).sum::<f64>();
            out[3 * n + j] = end - y[(i + 1) * n + j];
        }
    }
    Interpolant::sixth_order(x.to_vec(), y.to_vec(), col.f.clone(), n, interior)
}

/// Values and derivatives of the sixth-order interpolant on interval `i` at `s ∈ [0, 1]`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn eval_sixth(
    n: usize,
    h: f64,
    s: f64,
    yi: &[f64],
    fi: &[f64],
    fnext: &[f64],
    interior: &[f64],
    y: &mut [f64],
    dy: &mut [f64],
) {
    let (l, w) = basis(s);
    let blend = s * s * (3.0 - 2.0 * s);
    let dblend = 6.0 * s * (1.0 - s) / h;
    for j in 0..n {
        let g = [
            fi[j],
            interior[j],
            interior[n + j],
            interior[2 * n + j],
            fnext[j],
        ];
        let delta = interior[3 * n + j];
        let (mut sw, mut sl) = (0.0, 0.0);
        for b in 0..5 {
            sw += w[b] * g[b];
            sl += l[b] * g[b];
        }
        y[j] = yi[j] + h * sw - delta * blend;
        dy[j] = sl - delta * dblend;
    }
}

/// RMS relative defect of the interpolant on each interval (5-point Lobatto quadrature; the
/// defect vanishes at the nodes).
pub fn rms_residuals<P: BvpProblem + ?Sized>(
    rhs: &Rhs<'_, P>,
    spline: &Interpolant,
    x: &[f64],
    p: &[f64],
) -> Vec<f64> {
    let n = rhs.n;
    let m = x.len();
    let mut out = Vec::with_capacity(m - 1);
    let (mut f, mut yv, mut dv) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let c = 0.5 * (3.0f64 / 7.0).sqrt();
    for i in 0..m - 1 {
        let h = x[i + 1] - x[i];
        let mut sum = 0.0;
        for (s, weight) in [
            (0.5 - c, 49.0 / 90.0),
            (0.5, 32.0 / 45.0),
            (0.5 + c, 49.0 / 90.0),
        ] {
            let xs = x[i] + s * h;
            spline.eval_interval(i, xs, &mut yv, &mut dv);
            rhs.eval(xs, &yv, p, &mut f);
            for j in 0..n {
                let v = (dv[j] - f[j]) / (1.0 + f[j].abs());
                sum += weight * v * v;
            }
        }
        out.push((0.5 * sum).sqrt());
    }
    out
}
