//! The discrete shell as an optimization problem: degrees of freedom, fixed DOFs, total
//! energy (elastic − pV − f·x) and its assembly into a fixed sparse pattern.
//!
//! # Global DOF order
//! `[x0, y0, z0, x1, …, z_{n−1}, θ_0, …, θ_{ne−1}]`: node coordinates first, then one angle
//! per edge (see [`crate::shell`]). Fixed DOFs keep their value in the state vector; in the
//! assembled Hessian their rows and columns are replaced by the identity (times the mean
//! diagonal) and their gradient entries are kept (they are the reactions).
//!
//! # Assembly
//! Into the fixed [`Pattern`] (see [`crate::pattern`]): element derivatives are computed in
//! parallel (rayon, blocks of faces) and scattered serially, the scatter of one block
//! overlapping the derivatives of the next.

pub use crate::contact::Tip;
use crate::element;
use crate::mesh::Mesh;
use crate::ordered_sum::ordered_sum;
pub use crate::pattern::Pattern;
use crate::shell::{self, FaceRef, Material, Topology, NONE};
use rayon::prelude::*;

/// A shell problem: mesh, reference data, material, loads and constraints.
#[derive(Clone, Debug)]
pub struct ShellModel {
    /// the mesh (reference configuration)
    pub mesh: Mesh,
    /// connectivity
    pub topo: Topology,
    /// reference data per face
    pub refs: Vec<FaceRef>,
    /// material
    pub material: Material,
    /// internal pressure p \[Pa\]
    pub pressure: f64,
    /// point loads: (node, force vector \[N\]), potential −f·x
    pub point_loads: Vec<(usize, [f64; 3])>,
    /// rigid spherical indenter, if any
    pub tip: Option<Tip>,
    /// fixed-DOF mask
    pub fixed: Vec<bool>,
    /// reference state (positions, then edge angles)
    pub x_ref: Vec<f64>,
    /// sparse pattern of the Hessian
    pub pattern: Pattern,
}

/// Sizes of parallel work chunks.
const CHUNK: usize = 512;

impl ShellModel {
    /// Builds the model on a mesh whose nodes are the stress-free sphere.
    pub fn new(mesh: Mesh, material: Material, pressure: f64) -> Self {
        let topo = Topology::new(&mesh.tris);
        let n_nodes = mesh.nodes.len();
        let n_edges = topo.edges.len();
        let mut x_ref = Vec::with_capacity(3 * n_nodes + n_edges);
        for p in &mesh.nodes {
            x_ref.extend_from_slice(p);
        }
        x_ref.resize(3 * n_nodes + n_edges, 0.0);
        let mut edge_set = vec![false; n_edges];
        for (f, st) in topo.stencils.iter().enumerate() {
            let (x, has) = stencil_positions(&mesh.nodes, st);
            for i in 0..3 {
                let e = topo.face_edges[f][i];
                if !edge_set[e] {
                    edge_set[e] = true;
                    x_ref[3 * n_nodes + e] =
                        topo.face_edge_sign[f][i] * shell::reference_edge_angle(&x, has, i);
                }
            }
        }
        let refs = topo
            .stencils
            .iter()
            .enumerate()
            .map(|(f, st)| {
                let (x, has) = stencil_positions(&mesh.nodes, st);
                let th: [f64; 3] = std::array::from_fn(|i| {
                    topo.face_edge_sign[f][i] * x_ref[3 * n_nodes + topo.face_edges[f][i]]
                });
                shell::face_ref(&x, has, th)
            })
            .collect();
        let elements: Vec<[usize; 9]> = topo
            .stencils
            .iter()
            .enumerate()
            .map(|(f, st)| {
                let mut el = [NONE; 9];
                el[..6].copy_from_slice(st);
                for i in 0..3 {
                    el[6 + i] = n_nodes + topo.face_edges[f][i];
                }
                el
            })
            .collect();
        let pattern = Pattern::new(n_nodes, n_edges, &elements);
        let ndof = x_ref.len();
        ShellModel {
            mesh,
            topo,
            refs,
            material,
            pressure,
            point_loads: Vec::new(),
            tip: None,
            fixed: vec![false; ndof],
            x_ref,
            pattern,
        }
    }

    /// Number of DOFs.
    pub fn ndof(&self) -> usize {
        self.x_ref.len()
    }
    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.mesh.nodes.len()
    }
    /// DOF index of coordinate `c` of node `i`.
    pub fn node_dof(&self, i: usize, c: usize) -> usize {
        3 * i + c
    }
    /// DOF index of the angle of edge `e`.
    pub fn edge_dof(&self, e: usize) -> usize {
        3 * self.n_nodes() + e
    }
    /// Whether DOF `d` is an edge angle.
    pub fn is_angle(&self, d: usize) -> bool {
        d >= 3 * self.n_nodes()
    }

    /// Clamps ring `k` of the mesh: fixes its nodes and the angles of the edges joining two
    /// of its nodes.
    pub fn clamp_ring(&mut self, k: usize) {
        self.pin_ring(k);
        let on: std::collections::HashSet<usize> = self.mesh.rings[k].iter().copied().collect();
        for (e, ed) in self.topo.edges.iter().enumerate() {
            if on.contains(&ed[0]) && on.contains(&ed[1]) {
                let d = 3 * self.mesh.nodes.len() + e;
                self.fixed[d] = true;
            }
        }
    }

    /// Pins ring `k`: fixes the coordinates of its nodes (rotations free).
    pub fn pin_ring(&mut self, k: usize) {
        for &i in &self.mesh.rings[k] {
            for c in 0..3 {
                self.fixed[3 * i + c] = true;
            }
        }
    }

    /// Stencil positions, which neighbours exist, and the signed edge angles of face `f`.
    pub fn stencil_state(&self, x: &[f64], f: usize) -> ([[f64; 3]; 6], [bool; 3], [f64; 3]) {
        let st = &self.topo.stencils[f];
        let has = [st[3] != NONE, st[4] != NONE, st[5] != NONE];
        let p = std::array::from_fn(|k| {
            if st[k] == NONE {
                [0.0; 3]
            } else {
                [x[3 * st[k]], x[3 * st[k] + 1], x[3 * st[k] + 2]]
            }
        });
        let nn = self.n_nodes();
        let th = std::array::from_fn(|i| {
            self.topo.face_edge_sign[f][i] * x[3 * nn + self.topo.face_edges[f][i]]
        });
        (p, has, th)
    }

    /// Reference coordinates of each entity: nodes, then edge midpoints.
    pub fn entity_coords(&self) -> Vec<[f64; 3]> {
        let mut c = self.mesh.nodes.clone();
        for e in &self.topo.edges {
            let (a, b) = (self.mesh.nodes[e[0]], self.mesh.nodes[e[1]]);
            c.push([
                0.5 * (a[0] + b[0]),
                0.5 * (a[1] + b[1]),
                0.5 * (a[2] + b[2]),
            ]);
        }
        c
    }

    /// Fill-reducing DOF ordering ([`crate::pattern::nested_dissection`] of the entities).
    /// Returns `fwd` with `fwd[new] = old` DOF index.
    pub fn nested_dissection_order(&self) -> Vec<usize> {
        let coords = self.entity_coords();
        let adj = self.pattern.entity_adjacency();
        crate::pattern::nested_dissection(&coords, &adj, self.n_nodes())
    }

    /// Per face: (membrane energy, bending energy, swept volume).
    pub fn face_terms(&self, x: &[f64], f: usize) -> (f64, f64, f64) {
        let (p, has, th) = self.stencil_state(x, f);
        let (wm, wb) = shell::face_elastic_energy(&p, has, th, &self.refs[f], &self.material);
        (wm, wb, shell::face_volume(p[0], p[1], p[2]))
    }

    /// Enclosed (swept) volume of the state `x`.
    pub fn volume(&self, x: &[f64]) -> f64 {
        let [v] = ordered_sum(self.topo.stencils.len(), |f| {
            let st = &self.topo.stencils[f];
            let p = |k: usize| [x[3 * st[k]], x[3 * st[k] + 1], x[3 * st[k] + 2]];
            [shell::face_volume(p(0), p(1), p(2))]
        });
        v
    }

    /// Total energy and a magnitude for round-off estimates (sum of absolute terms).
    pub fn energy(&self, x: &[f64]) -> (f64, f64) {
        let p = self.pressure;
        let [mut e, mut mag] = ordered_sum(self.topo.stencils.len(), |f| {
            let (wm, wb, v) = self.face_terms(x, f);
            [wm + wb - p * v, wm.abs() + wb.abs() + (p * v).abs()]
        });
        if let Some(tip) = &self.tip {
            for i in 0..self.n_nodes() {
                if let Some((w, _, _)) = tip.node_terms([x[3 * i], x[3 * i + 1], x[3 * i + 2]]) {
                    e += w;
                    mag += w;
                }
            }
        }
        for (i, f) in &self.point_loads {
            let w = f[0] * x[3 * i] + f[1] * x[3 * i + 1] + f[2] * x[3 * i + 2];
            e -= w;
            mag += w.abs();
        }
        (e, mag)
    }

    pub(crate) fn element(&self, x: &[f64], f: usize) -> (element::ElementDerivs, [usize; 9]) {
        let (p, has, th) = self.stencil_state(x, f);
        let sign = self.topo.face_edge_sign[f];
        let mut d = element::face_elastic_derivs(&p, has, th, sign, &self.refs[f], &self.material);
        if self.pressure != 0.0 {
            let v = element::face_volume_derivs(&[p[0], p[1], p[2]]);
            d.e -= self.pressure * v.v;
            for a in 0..9 {
                d.g[a] -= self.pressure * v.g[a];
                for b in 0..9 {
                    d.h[a][b] -= self.pressure * v.h[a][b];
                }
            }
        }
        let st = &self.topo.stencils[f];
        let nn = self.n_nodes();
        let mut ent = [NONE; 9];
        ent[..6].copy_from_slice(st);
        for i in 0..3 {
            ent[6 + i] = nn + self.topo.face_edges[f][i];
        }
        (d, ent)
    }

    /// [`Self::scatter`] of a block of elements; returns their energy.
    fn scatter_block(
        &self,
        block: &[(element::ElementDerivs, [usize; 9])],
        grad: &mut [f64],
        hval: &mut [f64],
    ) -> f64 {
        let mut e = 0.0;
        for (d, ent) in block {
            e += d.e;
            self.pattern
                .scatter_element(&self.fixed, self.n_nodes(), d, ent, grad, hval);
        }
        e
    }

    /// Assembles energy, gradient (all DOFs, fixed included) and Hessian values in
    /// [`Pattern`] order (fixed rows/columns replaced by `diag_fixed` on the diagonal).
    /// Returns (energy, mean |diagonal| of the free DOFs).
    pub fn assemble(&self, x: &[f64], grad: &mut [f64], hval: &mut [f64]) -> (f64, f64) {
        grad.iter_mut().for_each(|g| *g = 0.0);
        hval.iter_mut().for_each(|h| *h = 0.0);
        let nn = self.n_nodes();
        let nf = self.topo.stencils.len();
        let mut energy = 0.0;
        // blocks of faces: the serial scatter of one block overlaps the parallel element
        // derivatives of the next
        // (a fixed block length, so that the energy's sum does not depend on the threads)
        let big = CHUNK * 8;
        let compute = |start: usize| -> Vec<(element::ElementDerivs, [usize; 9])> {
            (start..(start + big).min(nf))
                .into_par_iter()
                .with_min_len(64)
                .map(|f| self.element(x, f))
                .collect()
        };
        let mut block = compute(0);
        let mut start = big;
        loop {
            if start >= nf {
                energy += self.scatter_block(&block, grad, hval);
                break;
            }
            let (e, next) =
                rayon::join(|| self.scatter_block(&block, grad, hval), || compute(start));
            energy += e;
            block = next;
            start += big;
        }
        for (i, f) in &self.point_loads {
            for c in 0..3 {
                grad[3 * i + c] -= f[c];
                energy -= f[c] * x[3 * i + c];
            }
        }
        if let Some(tip) = &self.tip {
            for i in 0..nn {
                if let Some((w, g, h)) = tip.node_terms([x[3 * i], x[3 * i + 1], x[3 * i + 2]]) {
                    energy += w;
                    for a in 0..3 {
                        grad[3 * i + a] += g[a];
                        for b in a..3 {
                            if !self.fixed[3 * i + a] && !self.fixed[3 * i + b] {
                                hval[self.pattern.pos(nn, i, a, i, b)] += h[a][b];
                            }
                        }
                    }
                }
            }
        }
        let mean = self.pattern.fill_fixed_diagonal(&self.fixed, hval);
        (energy, mean)
    }
}

/// Stencil positions of a face from the reference node list.
pub fn stencil_positions(nodes: &[[f64; 3]], st: &[usize; 6]) -> ([[f64; 3]; 6], [bool; 3]) {
    let has = [st[3] != NONE, st[4] != NONE, st[5] != NONE];
    let x = std::array::from_fn(|k| {
        if st[k] == NONE {
            [0.0; 3]
        } else {
            nodes[st[k]]
        }
    });
    (x, has)
}

#[cfg(test)]
impl ShellModel {
    /// Test fixture: a spherical cap of unit radius and half-angle `angle` (rad), uniform
    /// element size `h`, E = 1, ν = 0.3, t = 0.02, clamped along its edge ring, under the
    /// pressure `pressure`.
    pub(crate) fn clamped_test_cap(angle: f64, h: f64, pressure: f64) -> ShellModel {
        let mesh = crate::mesh::Mesh::cap(1.0, angle, &crate::mesh::Sizing::uniform(h), 0);
        let mat = Material {
            young: 1.0,
            poisson: 0.3,
            thickness: 0.02,
        };
        let mut m = ShellModel::new(mesh, mat, pressure);
        let e = m.mesh.edge_ring();
        m.clamp_ring(e);
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Sizing;

    fn model() -> ShellModel {
        let mesh = Mesh::cap(1.0, 0.8, &Sizing::uniform(0.25), 0);
        let mat = Material {
            young: 1.0,
            poisson: 0.3,
            thickness: 0.05,
        };
        let mut m = ShellModel::new(mesh, mat, 0.01);
        m.point_loads.push((0, [0.0, 0.01, -0.02]));
        m
    }

    fn perturbed(m: &ShellModel) -> Vec<f64> {
        m.x_ref
            .iter()
            .enumerate()
            .map(|(i, v)| v + 0.02 * ((i as f64) * 0.37).sin())
            .collect()
    }

    /// Assembled gradient and Hessian (all DOFs free) against central differences of the
    /// assembled energy; the FD error falls as ε².
    #[test]
    fn assembled_derivatives_match_finite_differences() {
        let m = model();
        let x = perturbed(&m);
        let n = m.ndof();
        let mut g = vec![0.0; n];
        let mut h = vec![0.0; m.pattern.nnz()];
        let (e, _) = m.assemble(&x, &mut g, &mut h);
        assert!((e - m.energy(&x).0).abs() < 1e-12 * e.abs().max(1e-12));
        // dense upper Hessian
        let mut hd = vec![vec![0.0; n]; n];
        for j in 0..n {
            for p in m.pattern.col_ptr[j]..m.pattern.col_ptr[j + 1] {
                let i = m.pattern.row_idx[p];
                hd[i][j] = h[p];
                hd[j][i] = h[p];
            }
        }
        // the pattern's symmetric product against the dense matrix
        let v: Vec<f64> = (0..n).map(|i| ((i as f64) * 0.71).cos()).collect();
        let mut y = vec![0.0; n];
        m.pattern.sym_matvec(&h, &v, &mut y);
        for i in 0..n {
            let yd: f64 = (0..n).map(|j| hd[i][j] * v[j]).sum();
            assert!((y[i] - yd).abs() <= 1e-12 * (1.0 + yd.abs()), "row {i}");
        }
        let dofs: Vec<usize> = (0..n).step_by(7).collect();
        let mut errs = vec![];
        for eps in [2e-4, 1e-4] {
            let (mut eg, mut eh): (f64, f64) = (0.0, 0.0);
            for &k in &dofs {
                let mut xp = x.clone();
                let mut xm = x.clone();
                xp[k] += eps;
                xm[k] -= eps;
                let fd = (m.energy(&xp).0 - m.energy(&xm).0) / (2.0 * eps);
                eg = eg.max((fd - g[k]).abs());
                let mut gp = vec![0.0; n];
                let mut gm = vec![0.0; n];
                let mut hh = vec![0.0; m.pattern.nnz()];
                m.assemble(&xp, &mut gp, &mut hh);
                m.assemble(&xm, &mut gm, &mut hh);
                for l in 0..n {
                    eh = eh.max(((gp[l] - gm[l]) / (2.0 * eps) - hd[l][k]).abs());
                }
            }
            errs.push((eg, eh));
        }
        let gs = g.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        assert!(
            errs[0].0 < 1e-5 * gs && errs[0].1 < 1e-5 * gs / 0.01,
            "{errs:?} {gs}"
        );
        let (rg, rh) = (errs[0].0 / errs[1].0, errs[0].1 / errs[1].1);
        assert!(rg > 3.0 && rg < 5.0 && rh > 3.0 && rh < 5.0, "{errs:?}");
    }
}
