//! First-order forward-mode dual numbers and the gradient-only evaluation of the total
//! energy, for methods that need forces but no Hessian ([`crate::relaxation`]).
//!
//! A [`Dual<N>`] carries a value and its gradient with respect to `N` seed variables. The
//! element energies of [`crate::shell`] are generic over [`Real`], so the same code that the
//! Hessian assembly differentiates twice ([`crate::element`]) is differentiated once here,
//! over all 21 local DOFs of a face at once (18 stencil coordinates, 3 edge angles):
//! ~21 flops per operation instead of the jets' ~21²/2.
//!
//! [`crate::midedge`] also evaluates its closed-form gradient with duals: the Jacobian of a
//! gradient is the Hessian.
//!
//! Rules (standard calculus): `g(ab) = a g(b) + b g(a)`, `g(f(a)) = f'(a) g(a)`.

use crate::jet::Real;
use crate::model::ShellModel;
use crate::shell::{face_energy_from_forms, face_volume, forms, NDOF, NONE};
use rayon::prelude::*;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// Value and gradient with respect to `N` variables.
#[derive(Clone, Copy, Debug)]
pub struct Dual<const N: usize> {
    /// value
    pub v: f64,
    /// gradient
    pub g: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// The variable `i` with value `v` and derivative `d` (`d` = ±1 maps a signed DOF).
    #[inline]
    pub fn var(v: f64, i: usize, d: f64) -> Self {
        let mut r = Self::cst(v);
        r.g[i] = d;
        r
    }
    #[inline]
    fn unary(self, f: f64, df: f64) -> Self {
        let mut r = Self::cst(f);
        for a in 0..N {
            r.g[a] = df * self.g[a];
        }
        r
    }
}

impl<const N: usize> Real for Dual<N> {
    #[inline]
    fn cst(v: f64) -> Self {
        Dual { v, g: [0.0; N] }
    }
    #[inline]
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        self.unary(s, 0.5 / s)
    }
    #[inline]
    fn val(&self) -> f64 {
        self.v
    }
    #[inline]
    fn sin(self) -> Self {
        let (s, c) = self.v.sin_cos();
        self.unary(s, c)
    }
    #[inline]
    fn cos(self) -> Self {
        let (s, c) = self.v.sin_cos();
        self.unary(c, -s)
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: Self) -> Self {
        self.v += o.v;
        for a in 0..N {
            self.g[a] += o.g[a];
        }
        self
    }
}
impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: Self) -> Self {
        self.v -= o.v;
        for a in 0..N {
            self.g[a] -= o.g[a];
        }
        self
    }
}
impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self * -1.0
    }
}
impl<const N: usize> Add<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: f64) -> Self {
        self.v += o;
        self
    }
}
impl<const N: usize> Mul<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn mul(mut self, o: f64) -> Self {
        self.v *= o;
        for a in 0..N {
            self.g[a] *= o;
        }
        self
    }
}
impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        let mut r = Self::cst(self.v * o.v);
        for a in 0..N {
            r.g[a] = self.v * o.g[a] + o.v * self.g[a];
        }
        r
    }
}
impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.v;
        let q = self.v * inv;
        let mut r = Self::cst(q);
        for a in 0..N {
            r.g[a] = (self.g[a] - q * o.g[a]) * inv;
        }
        r
    }
}

/// Energy `W_m + W_b − p V` of face `f` and its gradient over the face's 21 local DOFs
/// (stencil coordinates `3k + c`, then the three edge angles, unsigned as stored in `x`).
pub fn face_gradient(model: &ShellModel, x: &[f64], f: usize) -> (f64, [f64; NDOF]) {
    let (p, has, th) = model.stencil_state(x, f);
    let sign = model.topo.face_edge_sign[f];
    let xd: [[Dual<NDOF>; 3]; 6] =
        std::array::from_fn(|k| std::array::from_fn(|c| Dual::var(p[k][c], 3 * k + c, 1.0)));
    let thd: [Dual<NDOF>; 3] = std::array::from_fn(|i| Dual::var(th[i], 18 + i, sign[i]));
    let (wm, wb) = face_energy_from_forms(forms(&xd, has, thd), &model.refs[f], &model.material);
    let mut e = wm + wb;
    if model.pressure != 0.0 {
        e = e - face_volume(xd[0], xd[1], xd[2]) * model.pressure;
    }
    (e.v, e.g)
}

/// Total energy of the state `x` (as [`ShellModel::energy`]) with its gradient over all
/// DOFs, fixed ones included (their entries are the reactions), without the Hessian.
pub fn energy_gradient(model: &ShellModel, x: &[f64], grad: &mut [f64]) -> f64 {
    grad.iter_mut().for_each(|g| *g = 0.0);
    let nn = model.n_nodes();
    let nf = model.topo.stencils.len();
    let mut energy = 0.0;
    let chunk = 4096;
    let mut start = 0;
    while start < nf {
        let end = (start + chunk).min(nf);
        let block: Vec<(f64, [f64; NDOF])> = (start..end)
            .into_par_iter()
            .with_min_len(64)
            .map(|f| face_gradient(model, x, f))
            .collect();
        for (k, (e, g)) in block.iter().enumerate() {
            let f = start + k;
            energy += e;
            let st = &model.topo.stencils[f];
            for a in 0..18 {
                let node = st[a / 3];
                if node != NONE {
                    grad[3 * node + a % 3] += g[a];
                }
            }
            for i in 0..3 {
                grad[model.edge_dof(model.topo.face_edges[f][i])] += g[18 + i];
            }
        }
        start = end;
    }
    for (i, f) in &model.point_loads {
        for c in 0..3 {
            grad[3 * i + c] -= f[c];
            energy -= f[c] * x[3 * i + c];
        }
    }
    if let Some(tip) = &model.tip {
        for i in 0..nn {
            if let Some((w, g, _)) = tip.node_terms([x[3 * i], x[3 * i + 1], x[3 * i + 2]]) {
                energy += w;
                for c in 0..3 {
                    grad[3 * i + c] += g[c];
                }
            }
        }
    }
    energy
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{Mesh, Sizing};
    use crate::shell::Material;

    /// The dual-number gradient equals the gradient of the Hessian assembly (nested jets,
    /// themselves checked against finite differences in `element`) and the energy equals
    /// [`ShellModel::energy`], on a pressurized, clamped, randomly deformed cap.
    #[test]
    fn gradient_matches_the_jet_assembly() {
        let mesh = Mesh::cap(1.0, 0.3, &Sizing::uniform(0.05), 0);
        let mat = Material {
            young: 1.0,
            poisson: 0.3,
            thickness: 1e-2,
        };
        let mut model = ShellModel::new(mesh, mat, 1e-3);
        let last = model.mesh.rings.len() - 1;
        model.clamp_ring(last);
        let mut x = model.x_ref.clone();
        let mut s = 12345u64;
        for v in x.iter_mut() {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            *v += 1e-3 * ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5);
        }
        let n = model.ndof();
        let (mut g_jet, mut g_dual) = (vec![0.0; n], vec![0.0; n]);
        let mut hval = vec![0.0; model.pattern.row_idx.len()];
        let (e_jet, _) = model.assemble(&x, &mut g_jet, &mut hval);
        let e_dual = energy_gradient(&model, &x, &mut g_dual);
        let (e_val, _) = model.energy(&x);
        let gmax = g_jet.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let err = g_jet
            .iter()
            .zip(&g_dual)
            .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()));
        // both sum the same per-face terms in the same order: agreement to round-off
        assert!(err <= 1e-12 * gmax, "gradient error {err} of {gmax}");
        assert!(
            (e_dual - e_jet).abs() <= 1e-12 * e_jet.abs(),
            "{e_dual} {e_jet}"
        );
        assert!(
            (e_dual - e_val).abs() <= 1e-12 * e_val.abs(),
            "{e_dual} {e_val}"
        );
    }
}
