//! Derivatives of the element energies of [`crate::shell`]: the elastic energy of a face
//! (membrane + bending) with its gradient and Hessian over the 21 local DOFs, and the swept
//! volume with its derivatives over the face's 9 coordinates.
//!
//! # Two derivations of the same energy
//! * [`face_elastic_derivs`] (used by the solver): the energy is a quadratic function
//!   `W(s)` of the fundamental forms `s = [a11, a12, a22, b11, b12, b22]`, and
//!   `s = L q` is linear in `q = [a11, a12, a22, Z0, Z1, Z2]` ([`crate::midedge`]:
//!   `b11 = 2(Z0+Z1)`, `b12 = 2Z0`, `b22 = 2(Z0+Z2)`). The `a`'s have closed-form
//!   gradients and constant Hessians, the `Z_k` closed-form gradients whose Jacobian
//!   (the Hessian) is taken by first-order duals; then
//!   `∇²W = Jᵀ (Lᵀ W_ss L) J + Σ_k (Lᵀ W_s)_k ∇²q_k` with `J = ∂q/∂(DOFs)`.
//! * [`face_elastic_derivs_jet`] (the reference in the tests): the energy as written in
//!   [`crate::shell`], generically over [`Real`], evaluated with nested second-order
//!   [`Jet`]s: each mid-edge quantity `m_j·e_i` over the 13 DOFs `[v0,v1,v2,w_j,θ_j]` (the
//!   face normal over the 9 face coordinates, lifted), then the energy over the 9
//!   quantities `[a11, a12, a22, m_j·e_i]`, and the chain rule once per face. About 4–6×
//!   slower (`step_phases` prints both).

use crate::dual::Dual;
use crate::jet::{v3, Jet, Real};
use crate::midedge::{self, NVAR};
use crate::shell::{
    face_energy_from_forms, face_volume, midedge, unit_normal, FaceRef, Material, NDOF,
};

/// Element output: energy, gradient and Hessian over the 21 local DOFs.
#[derive(Clone, Debug)]
pub struct ElementDerivs {
    /// energy (membrane + bending)
    pub e: f64,
    /// gradient
    pub g: [f64; NDOF],
    /// Hessian
    pub h: [[f64; NDOF]; NDOF],
}

/// Elastic energy of one face with gradient and Hessian in the local DOF order of
/// [`crate::shell`], by the closed-form route of the module doc. `theta` are the signed edge
/// angles `s_i θ_i`; `sign` the signs `s_i` (needed to map derivatives back to the unsigned
/// DOFs).
pub fn face_elastic_derivs(
    x: &[[f64; 3]; 6],
    has: [bool; 3],
    theta: [f64; 3],
    sign: [f64; 3],
    r: &FaceRef,
    mat: &Material,
) -> ElementDerivs {
    let xf = [x[0], x[1], x[2]];
    let e1 = v3::sub(x[0], x[2]);
    let e2 = v3::sub(x[1], x[0]);
    let a = [v3::dot(e2, e2), -v3::dot(e2, e1), v3::dot(e1, e1)];
    let mut z = [0.0; 3];
    let mut zg = [[0.0; NVAR]; 3];
    let mut zh = [[[0.0; NVAR]; NVAR]; 3];
    for k in 0..3 {
        let w = if has[k] { Some(x[3 + k]) } else { None };
        (z[k], zg[k], zh[k]) = midedge::z_derivatives(&xf, k, w, theta[k]);
    }
    // W(s) is quadratic: one 6-variable jet gives W_s and the constant W_ss exactly
    let s = [
        a[0],
        a[1],
        a[2],
        2.0 * (z[0] + z[1]),
        2.0 * z[0],
        2.0 * (z[0] + z[2]),
    ];
    let sv: [Jet<6>; 6] = std::array::from_fn(|k| Jet::<6>::var(s[k], k));
    let (wm, wb) = face_energy_from_forms(sv, r, mat);
    let mut w = wm + wb;
    w.symmetrize();
    // s = L q, L = [I3, 0; 0, Lb], Lb = [[2,2,0],[2,0,0],[2,0,2]]
    const LB: [[f64; 3]; 3] = [[2.0, 2.0, 0.0], [2.0, 0.0, 0.0], [2.0, 0.0, 2.0]];
    let lmat = |i: usize, j: usize| -> f64 {
        match (i < 3, j < 3) {
            (true, true) => f64::from(u8::from(i == j)),
            (false, false) => LB[i - 3][j - 3],
            _ => 0.0,
        }
    };
    let wq: [f64; 6] = std::array::from_fn(|j| (0..6).map(|i| lmat(i, j) * w.g[i]).sum());
    let mut wqq = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..6 {
            let mut acc = 0.0;
            for k in 0..6 {
                let lki = lmat(k, i);
                if lki != 0.0 {
                    for l in 0..6 {
                        acc += lki * w.h[k][l] * lmat(l, j);
                    }
                }
            }
            wqq[i][j] = acc;
        }
    }
    // Jacobian of q over the 21 element DOFs
    let mut jac = [[0.0f64; NDOF]; 6];
    for d in 0..3 {
        jac[0][d] = -2.0 * e2[d];
        jac[0][3 + d] = 2.0 * e2[d];
        jac[1][d] = e1[d] - e2[d];
        jac[1][3 + d] = -e1[d];
        jac[1][6 + d] = e2[d];
        jac[2][d] = 2.0 * e1[d];
        jac[2][6 + d] = -2.0 * e1[d];
    }
    let local = |k: usize, v: usize| -> (usize, f64) {
        if v < 9 {
            (v, 1.0)
        } else if v < 12 {
            (9 + 3 * k + (v - 9), 1.0)
        } else {
            (18 + k, sign[k])
        }
    };
    let mut out = ElementDerivs {
        e: w.v,
        g: [0.0; NDOF],
        h: [[0.0; NDOF]; NDOF],
    };
    for k in 0..3 {
        for v in 0..NVAR {
            let (a, sa) = local(k, v);
            jac[3 + k][a] = zg[k][v] * sa;
        }
    }
    for q in 0..6 {
        for a in 0..NDOF {
            out.g[a] += wq[q] * jac[q][a];
        }
    }
    // Σ_k W_q ∇²q_k: the a's (constant, multiples of I3 on vertex blocks), then the Z's
    let (w0, w1, w2) = (wq[0], wq[1], wq[2]);
    let blocks = [
        (0, 0, 2.0 * (w0 + w1 + w2)),
        (1, 1, 2.0 * w0),
        (2, 2, 2.0 * w2),
        (0, 1, -2.0 * w0 - w1),
        (0, 2, -w1 - 2.0 * w2),
        (1, 2, w1),
    ];
    for (i, j, c) in blocks {
        for d in 0..3 {
            out.h[3 * i + d][3 * j + d] += c;
            if i != j {
                out.h[3 * j + d][3 * i + d] += c;
            }
        }
    }
    for k in 0..3 {
        let wk = wq[3 + k];
        for u in 0..NVAR {
            let (a, sa) = local(k, u);
            for v in 0..NVAR {
                let (b, sb) = local(k, v);
                out.h[a][b] += wk * zh[k][u][v] * sa * sb;
            }
        }
    }
    // Jᵀ W_qq J
    add_jt_w_j(&mut out.h, &wqq, &jac);
    out
}

/// `h += Jᵀ W J` for the Jacobian `J` (M × NDOF, mostly zeros) of M intermediate
/// quantities and their Hessian `W` (M × M): the Gauss–Newton part of the chain rule of
/// both derivations.
fn add_jt_w_j<const M: usize>(
    h: &mut [[f64; NDOF]; NDOF],
    w: &[[f64; M]; M],
    jac: &[[f64; NDOF]; M],
) {
    let mut wj = [[0.0f64; NDOF]; M];
    for i in 0..M {
        for l in 0..M {
            let c = w[i][l];
            if c != 0.0 {
                for b in 0..NDOF {
                    wj[i][b] += c * jac[l][b];
                }
            }
        }
    }
    for i in 0..M {
        for a in 0..NDOF {
            let ja = jac[i][a];
            if ja != 0.0 {
                for b in 0..NDOF {
                    h[a][b] += ja * wj[i][b];
                }
            }
        }
    }
}

/// Energy and gradient of one face (no Hessian) by the closed-form route of
/// [`face_elastic_derivs`], in plain `f64`: for force-only methods (dynamic relaxation).
pub fn face_elastic_gradient(
    x: &[[f64; 3]; 6],
    has: [bool; 3],
    theta: [f64; 3],
    sign: [f64; 3],
    r: &FaceRef,
    mat: &Material,
) -> (f64, [f64; NDOF]) {
    let xf = [x[0], x[1], x[2]];
    let e1 = v3::sub(x[0], x[2]);
    let e2 = v3::sub(x[1], x[0]);
    let a = [v3::dot(e2, e2), -v3::dot(e2, e1), v3::dot(e1, e1)];
    let mut z = [0.0; 3];
    let mut zg = [[0.0; NVAR]; 3];
    for k in 0..3 {
        let w = if has[k] { Some(x[3 + k]) } else { None };
        (z[k], zg[k]) = midedge::z_and_gradient(xf, k, w, theta[k]);
    }
    let s = [
        a[0],
        a[1],
        a[2],
        2.0 * (z[0] + z[1]),
        2.0 * z[0],
        2.0 * (z[0] + z[2]),
    ];
    let sv: [Dual<6>; 6] = std::array::from_fn(|k| Dual::<6>::var(s[k], k, 1.0));
    let (wm, wb) = face_energy_from_forms(sv, r, mat);
    let w = wm + wb;
    // W_q = Lᵀ W_s (module doc)
    let ws = w.g;
    let wz = [2.0 * (ws[3] + ws[4] + ws[5]), 2.0 * ws[3], 2.0 * ws[5]];
    let mut g = [0.0; NDOF];
    for d in 0..3 {
        g[d] = -2.0 * e2[d] * ws[0] + (e1[d] - e2[d]) * ws[1] + 2.0 * e1[d] * ws[2];
        g[3 + d] = 2.0 * e2[d] * ws[0] - e1[d] * ws[1];
        g[6 + d] = e2[d] * ws[1] - 2.0 * e1[d] * ws[2];
    }
    for k in 0..3 {
        for v in 0..9 {
            g[v] += wz[k] * zg[k][v];
        }
        for c in 0..3 {
            g[9 + 3 * k + c] += wz[k] * zg[k][9 + c];
        }
        g[18 + k] += wz[k] * zg[k][12] * sign[k];
    }
    (w.v, g)
}

/// The same derivatives as [`face_elastic_derivs`] by nested jets over the energy as written
/// in [`crate::shell`] (the reference of the tests; see the module doc).
pub fn face_elastic_derivs_jet(
    x: &[[f64; 3]; 6],
    has: [bool; 3],
    theta: [f64; 3],
    sign: [f64; 3],
    r: &FaceRef,
    mat: &Material,
) -> ElementDerivs {
    type J13 = Jet<13>;
    let x9: [[Jet<9>; 3]; 3] =
        std::array::from_fn(|a| std::array::from_fn(|c| Jet::<9>::var(x[a][c], 3 * a + c)));
    let nf9 = unit_normal(x9[0], x9[1], x9[2]);
    let map9: [usize; 9] = std::array::from_fn(|k| k);
    let nf: [J13; 3] = std::array::from_fn(|c| J13::lift(&nf9[c], &map9));
    let xf: [[J13; 3]; 3] =
        std::array::from_fn(|a| std::array::from_fn(|c| J13::var(x[a][c], 3 * a + c)));
    // q = [a11, a12, a22, then m_j·e_i for (j,i) in ORDER]; q's variable maps are those of j
    const ORDER: [(usize, usize); 6] = [(1, 0), (2, 0), (2, 1), (0, 1), (0, 2), (1, 2)];
    let mut q: [J13; 9] = [J13::cst(0.0); 9];
    let qj: [usize; 9] = [0, 0, 0, 1, 2, 2, 0, 0, 1];
    {
        let e1 = v3::sub(xf[0], xf[2]);
        let e2 = v3::sub(xf[1], xf[0]);
        q[0] = v3::dot(e2, e2);
        q[1] = -v3::dot(e2, e1);
        q[2] = v3::dot(e1, e1);
    }
    let mut me = [[J13::cst(0.0); 3]; 3];
    for j in 0..3 {
        let w = if has[j] {
            Some(std::array::from_fn(|c| J13::var(x[3 + j][c], 9 + c)))
        } else {
            None
        };
        let th = J13::var(theta[j], 12);
        let (sp, t) = midedge(xf, nf, j, w, th);
        for i in 0..3 {
            if i != j {
                let e = v3::sub(xf[(i + 2) % 3], xf[(i + 1) % 3]);
                me[j][i] = sp * v3::dot(t, e);
            }
        }
    }
    for (k, &(j, i)) in ORDER.iter().enumerate() {
        q[3 + k] = me[j][i];
    }
    for qk in q.iter_mut() {
        qk.symmetrize();
    }
    // W(q) with a 9-variable jet
    let qv: [Jet<9>; 9] = std::array::from_fn(|k| Jet::<9>::var(q[k].v, k));
    let beta0 = (qv[3] - qv[4]) * 2.0; // m1·e0 − m2·e0
    let beta1 = (qv[5] - qv[6]) * 2.0; // m2·e1 − m0·e1
    let beta2 = (qv[7] - qv[8]) * 2.0; // m0·e2 − m1·e2
    let s = [
        qv[0],
        qv[1],
        qv[2],
        beta2,
        (beta1 + beta2 - beta0) * 0.5,
        beta1,
    ];
    let (wm, wb) = face_energy_from_forms(s, r, mat);
    let mut w = wm + wb;
    w.symmetrize();
    // local maps of the 13 variables of mid-edge j into the 21 element DOFs (θ with sign)
    let maps: [[usize; 13]; 3] = std::array::from_fn(|j| {
        std::array::from_fn(|k| {
            if k < 9 {
                k
            } else if k < 12 {
                9 + 3 * j + (k - 9)
            } else {
                18 + j
            }
        })
    });
    let mut out = ElementDerivs {
        e: w.v,
        g: [0.0; NDOF],
        h: [[0.0; NDOF]; NDOF],
    };
    let mut jac = [[0.0f64; NDOF]; 9];
    for k in 0..9 {
        let j = qj[k];
        let map = &maps[j];
        let sc = |a: usize| if a == 12 { sign[j] } else { 1.0 };
        let wk = w.g[k];
        for a in 0..13 {
            let ga = q[k].g[a] * sc(a);
            jac[k][map[a]] = ga;
            out.g[map[a]] += wk * ga;
            if wk != 0.0 {
                for b in 0..13 {
                    out.h[map[a]][map[b]] += wk * q[k].h[a][b] * sc(a) * sc(b);
                }
            }
        }
    }
    add_jt_w_j(&mut out.h, &w.h, &jac);
    out
}

/// Swept volume of one face, `V = v0·(v1×v2)/6`, with gradient and Hessian over
/// `[v0,v1,v2]` (9 DOFs) in closed form: `∂V/∂v_a = v_b × v_c / 6` and
/// `∂²V/∂v_a∂v_b = −[v_c]ₓ/6` for `(a,b,c)` cyclic (`[u]ₓ` the cross-product matrix).
pub fn face_volume_derivs(x: &[[f64; 3]; 3]) -> Jet<9> {
    let mut v = Jet::<9>::cst(face_volume(x[0], x[1], x[2]));
    for (a, b, c) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)] {
        let g = v3::cross(x[b], x[c]);
        let u = x[c];
        // −[u]ₓ / 6
        let m = [[0.0, u[2], -u[1]], [-u[2], 0.0, u[0]], [u[1], -u[0], 0.0]];
        for i in 0..3 {
            v.g[3 * a + i] = g[i] / 6.0;
            for j in 0..3 {
                v.h[3 * a + i][3 * b + j] = m[i][j] / 6.0;
                v.h[3 * b + j][3 * a + i] = m[i][j] / 6.0;
            }
        }
    }
    v
}

/// [`face_volume_derivs`] by a jet over [`face_volume`] (reference of the tests).
pub fn face_volume_derivs_jet(x: &[[f64; 3]; 3]) -> Jet<9> {
    let x9: [[Jet<9>; 3]; 3] =
        std::array::from_fn(|a| std::array::from_fn(|c| Jet::<9>::var(x[a][c], 3 * a + c)));
    let mut v = face_volume(x9[0], x9[1], x9[2]);
    v.symmetrize();
    v
}
#[cfg(test)]
mod tests;
