//! Cyclic symmetry: pure-m states solved on one sector of angle 2π/m.
//!
//! A state with m-fold symmetry is invariant under the rotation `R` by 2π/m about the axis.
//! On a mesh that the rotation maps onto itself ([`crate::mesh::Mesh::cap_cyclic`]) such a state is
//! fixed by one *sector*: one master node per node orbit, one master edge per edge orbit,
//! and every other node `n = rot^s(master)` has `x_n = R^s x_master`; an edge angle, a scalar
//! about the edge's stored direction (lower → higher node index, [`crate::shell`]), maps to
//! the image edge as `θ_{rot e} = σ_e θ_e` with `σ_e = +1` where the rotation keeps the
//! stored direction and −1 where it reverses it. The axis nodes (pole, south pole) are
//! fixed points: their in-plane coordinates are held at zero.
//!
//! The faces fall into m congruent classes, so the energy of the whole shell (elastic and
//! gas work −pV, V being a sum over faces) is m times the energy of one face per orbit;
//! the indenter acts on the axis and on whole node orbits (orbit size times a master's
//! penalty). Gradient and Hessian follow by the chain rule through `R^s`:
//! `g_q = m Σ_f R^{sᵀ} g_f`, `H_qq' = m Σ_f R^{sᵀ} H_f R^{s'}`. The reduced problem is an
//! [`EnergyProblem`], solved by the same Newton, Cholesky and METIS ordering as the whole
//! shell; [`CyclicModel::expand`] puts a sector state back on the whole mesh, where
//! [`CyclicModel::full_stability`] factorizes the *full* Hessian: the pure-m state is stable
//! on the whole shell iff that Cholesky succeeds (modes of every m, not only multiples of m).
//!
//! A residual of the reduced problem at a master node is the sum over its orbit, m times the
//! whole shell's residual at that node: a reduced solve to `rtol` is m times tighter there.

use crate::element::ElementDerivs;
use crate::model::ShellModel;
use crate::ordered_sum::ordered_sum;
use crate::pattern::Pattern;
use crate::shell::NONE;
use crate::solver::EnergyProblem;
use rayon::prelude::*;

mod rotation;
use rotation::apply;
pub use rotation::{rotation, CyclicSymmetry};

/// The whole shell reduced to one sector of an m-fold symmetric mesh (module doc).
#[derive(Clone, Debug)]
pub struct CyclicModel {
    /// the whole shell on the symmetric mesh, with its constraints (kept in step with the
    /// reduced ones by [`CyclicModel::refresh_constraints`])
    pub full: ShellModel,
    /// the rotation's maps
    pub symmetry: CyclicSymmetry,
    /// master node (full index) of each reduced node
    pub master_nodes: Vec<usize>,
    /// master edge (full index) of each reduced edge
    pub master_edges: Vec<usize>,
    /// one face per face orbit
    pub master_faces: Vec<usize>,
    /// per full node: (reduced node, power s of the rotation from its master)
    node_class: Vec<(usize, usize)>,
    /// per full edge: (reduced edge, sign of its angle relative to the master's)
    edge_class: Vec<(usize, f64)>,
    /// orbit size of each reduced node (1 on the axis, else m)
    orbit: Vec<f64>,
    /// R^s, s = 0..m
    rot: Vec<[[f64; 3]; 3]>,
    /// fixed reduced DOFs
    pub fixed: Vec<bool>,
    /// reduced reference state
    pub x_ref: Vec<f64>,
    /// sparse pattern of the reduced Hessian
    pub pattern: Pattern,
}

impl CyclicModel {
    /// The reduction of `full` (on a mesh from [`crate::mesh::Mesh::cap_cyclic`] with the same m). Its
    /// point loads must act on axis nodes, its tip (if any) be centred on the axis.
    pub fn new(full: ShellModel, m: usize) -> Result<Self, String> {
        let symmetry = CyclicSymmetry::new(&full.mesh, &full.topo, m)?;
        let nn = full.n_nodes();
        let ne = full.topo.edges.len();
        let mut node_class = vec![(NONE, 0); nn];
        let (mut master_nodes, mut orbit) = (Vec::new(), Vec::new());
        for i in 0..nn {
            if node_class[i].0 != NONE {
                continue;
            }
            let r = master_nodes.len();
            master_nodes.push(i);
            let (mut j, mut s) = (i, 0);
            while node_class[j].0 == NONE {
                node_class[j] = (r, s);
                j = symmetry.node_image[j];
                s += 1;
            }
            orbit.push(s as f64);
        }
        let mut edge_class = vec![(NONE, 0.0); ne];
        let mut master_edges = Vec::new();
        for e in 0..ne {
            if edge_class[e].0 != NONE {
                continue;
            }
            let r = master_edges.len();
            master_edges.push(e);
            let (mut j, mut sign) = (e, 1.0);
            while edge_class[j].0 == NONE {
                edge_class[j] = (r, sign);
                sign *= symmetry.edge_sign[j];
                j = symmetry.edge_image[j];
            }
        }
        let mut seen = vec![false; full.topo.stencils.len()];
        let mut master_faces = Vec::new();
        for f in 0..seen.len() {
            if seen[f] {
                continue;
            }
            master_faces.push(f);
            let mut g = f;
            while !seen[g] {
                seen[g] = true;
                g = symmetry.face_image[g];
            }
        }
        for (i, _) in &full.point_loads {
            if orbit[node_class[*i].0] != 1.0 {
                return Err(format!(
                    "symmetry.sectors = {m}: a point load acts off the axis (node {i})"
                ));
            }
        }
        if let Some(t) = &full.tip {
            if t.centre[0].abs() + t.centre[1].abs() > 1e-12 * full.mesh.radius {
                return Err(format!(
                    "symmetry.sectors = {m}: the indenter is not on the axis"
                ));
            }
        }
        let (nr, ner) = (master_nodes.len(), master_edges.len());
        let elements: Vec<[usize; 9]> = master_faces
            .iter()
            .map(|&f| {
                let st = &full.topo.stencils[f];
                let mut el = [NONE; 9];
                for k in 0..6 {
                    if st[k] != NONE {
                        el[k] = node_class[st[k]].0;
                    }
                }
                for i in 0..3 {
                    el[6 + i] = nr + edge_class[full.topo.face_edges[f][i]].0;
                }
                el
            })
            .collect();
        let pattern = Pattern::new(nr, ner, &elements);
        let rot = (0..m).map(|k| rotation(m, k)).collect();
        let mut model = CyclicModel {
            x_ref: Vec::new(),
            fixed: Vec::new(),
            full,
            symmetry,
            master_nodes,
            master_edges,
            master_faces,
            node_class,
            edge_class,
            orbit,
            rot,
            pattern,
        };
        model.x_ref = model.restrict(&model.full.x_ref);
        model.refresh_constraints();
        Ok(model)
    }

    /// m
    pub fn sectors(&self) -> usize {
        self.symmetry.sectors
    }

    /// Reduced DOFs fixed where the full model's master DOFs are, and the in-plane
    /// coordinates of the axis nodes (fixed points of the rotation). Call after changing
    /// `full.fixed`.
    pub fn refresh_constraints(&mut self) {
        let nr = self.master_nodes.len();
        let mut fixed = vec![false; 3 * nr + self.master_edges.len()];
        for (r, &i) in self.master_nodes.iter().enumerate() {
            for c in 0..3 {
                fixed[3 * r + c] = self.full.fixed[3 * i + c];
            }
            if self.orbit[r] == 1.0 {
                fixed[3 * r] = true;
                fixed[3 * r + 1] = true;
            }
        }
        let nn = self.full.n_nodes();
        for (r, &e) in self.master_edges.iter().enumerate() {
            fixed[3 * nr + r] = self.full.fixed[3 * nn + e];
        }
        self.fixed = fixed;
    }

    /// Reduced node of a full node (e.g. the pole).
    pub fn reduced_node(&self, i: usize) -> usize {
        self.node_class[i].0
    }

    /// The master DOFs of a full state (exact for a symmetric state).
    pub fn restrict(&self, x: &[f64]) -> Vec<f64> {
        let nn = self.full.n_nodes();
        let mut q = Vec::with_capacity(3 * self.master_nodes.len() + self.master_edges.len());
        for &i in &self.master_nodes {
            q.extend_from_slice(&x[3 * i..3 * i + 3]);
        }
        for &e in &self.master_edges {
            q.push(x[3 * nn + e]);
        }
        q
    }

    /// The whole shell's state of a sector state: `x_n = R^s q_master`, `θ_e = σ θ_master`.
    pub fn expand(&self, q: &[f64]) -> Vec<f64> {
        let nn = self.full.n_nodes();
        let nr = self.master_nodes.len();
        let mut x = vec![0.0; self.full.ndof()];
        for (n, &(r, s)) in self.node_class.iter().enumerate() {
            let p = apply(&self.rot[s], [q[3 * r], q[3 * r + 1], q[3 * r + 2]]);
            x[3 * n..3 * n + 3].copy_from_slice(&p);
        }
        for (e, &(r, sign)) in self.edge_class.iter().enumerate() {
            x[3 * nn + e] = sign * q[3 * nr + r];
        }
        x
    }

    /// Stretching, bending and gas (−pV) energies of the whole shell at a sector state.
    pub fn energies(&self, q: &[f64]) -> (f64, f64, f64) {
        let x = self.expand(q);
        let m = self.sectors() as f64;
        let [wm, wb, v] = ordered_sum(self.master_faces.len(), |k| {
            let (wm, wb, v) = self.full.face_terms(&x, self.master_faces[k]);
            [wm, wb, v]
        });
        (m * wm, m * wb, -self.full.pressure * m * v)
    }

    /// Force on the axis node `i` along z (the point indenter's reaction) from a reduced
    /// gradient: −∂E/∂z there.
    pub fn axial_force(&self, grad: &[f64], i: usize) -> f64 {
        -grad[3 * self.node_class[i].0 + 2]
    }

    /// The whole shell's stability at a sector state: the Cholesky factorization of the
    /// full unshifted Hessian (positive definite = stable against modes of every m). Where it
    /// fails and `eigen` is set, the lowest eigenvalue and its azimuthal number from the
    /// Lanczos solver.
    pub fn full_stability(&self, q: &[f64], eigen: bool) -> Result<FullStability, String> {
        let x = self.expand(q);
        let full = &self.full;
        let mut g = vec![0.0; full.ndof()];
        let mut h = vec![0.0; full.pattern.nnz()];
        full.assemble(&x, &mut g, &mut h);
        let mut fact = crate::solver::Factorizer::new(full)?;
        if fact.factorize(full, &h) {
            return Ok(FullStability {
                stable: true,
                lowest: None,
            });
        }
        if !eigen {
            return Ok(FullStability {
                stable: false,
                lowest: None,
            });
        }
        let metric = crate::modes::lumped_metric(full);
        let (st, _) = crate::stability::analyse(full, &mut fact, &h, &metric, 2, false)
            .map_err(|e| format!("full-shell eigenvalues: {e}"))?;
        Ok(FullStability {
            stable: false,
            lowest: Some((st.lowest(), st.mode_m)),
        })
    }

    /// The lumped metric of [`crate::modes::lumped_metric`] summed over each orbit (so that
    /// `qᵀ M_r q = vᵀ M v` for the expanded `v`); zero at fixed DOFs.
    pub fn lumped_metric(&self) -> Vec<f64> {
        let mf = crate::modes::lumped_metric(&self.full);
        let mut w = self.restrict(&mf);
        let nr = self.master_nodes.len();
        let m = self.sectors() as f64;
        for (d, v) in w.iter_mut().enumerate() {
            let orbit = if d < 3 * nr { self.orbit[d / 3] } else { m };
            *v = if self.fixed[d] { 0.0 } else { orbit * *v };
        }
        w
    }

    /// One face's derivatives (whole-shell weight m) in reduced DOFs: gradient and Hessian
    /// `m Gᵀ g`, `m Gᵀ H G` with `G` the block-diagonal `R^s` / `σ` of its slots, and the
    /// reduced entities of its slots.
    fn reduced_element(&self, x: &[f64], f: usize) -> (Box<ElementDerivs>, [usize; 9]) {
        let (d, ent) = self.full.element(x, f);
        let mut d = Box::new(d);
        let nn = self.full.n_nodes();
        let nr = self.master_nodes.len();
        let m = self.sectors() as f64;
        let mut rent = [NONE; 9];
        // per local DOF: the 3×3 block (node slots) or the sign (edge slots)
        let mut blocks: [Option<&[[f64; 3]; 3]>; 6] = [None; 6];
        let mut signs = [1.0; 3];
        for k in 0..6 {
            if ent[k] != NONE {
                let (r, s) = self.node_class[ent[k]];
                rent[k] = r;
                blocks[k] = Some(&self.rot[s]);
            }
        }
        for i in 0..3 {
            let (r, sg) = self.edge_class[ent[6 + i] - nn];
            rent[6 + i] = nr + r;
            signs[i] = sg;
        }
        // columns: H ← H G
        for row in d.h.iter_mut() {
            for k in 0..6 {
                if let Some(r) = blocks[k] {
                    let v = [row[3 * k], row[3 * k + 1], row[3 * k + 2]];
                    for c in 0..3 {
                        row[3 * k + c] = v[0] * r[0][c] + v[1] * r[1][c] + v[2] * r[2][c];
                    }
                }
            }
            for i in 0..3 {
                row[18 + i] *= signs[i];
            }
        }
        // rows: H ← Gᵀ H, g ← Gᵀ g
        for k in 0..6 {
            if let Some(r) = blocks[k] {
                for col in 0..21 {
                    let v = [d.h[3 * k][col], d.h[3 * k + 1][col], d.h[3 * k + 2][col]];
                    for c in 0..3 {
                        d.h[3 * k + c][col] = r[0][c] * v[0] + r[1][c] * v[1] + r[2][c] * v[2];
                    }
                }
                let v = [d.g[3 * k], d.g[3 * k + 1], d.g[3 * k + 2]];
                for c in 0..3 {
                    d.g[3 * k + c] = r[0][c] * v[0] + r[1][c] * v[1] + r[2][c] * v[2];
                }
            }
        }
        for i in 0..3 {
            for col in 0..21 {
                d.h[18 + i][col] *= signs[i];
            }
            d.g[18 + i] *= signs[i];
        }
        d.e *= m;
        d.g.iter_mut().for_each(|v| *v *= m);
        d.h.iter_mut().flatten().for_each(|v| *v *= m);
        (d, rent)
    }

    /// Adds a reduced element into the gradient and the upper Hessian (free DOFs). Two
    /// slots may carry the same reduced entity (a node and its image in one stencil): every
    /// ordered slot pair is visited and the upper triangle of each entity block kept.
    fn scatter(&self, d: &ElementDerivs, ent: &[usize; 9], grad: &mut [f64], hval: &mut [f64]) {
        let nr = self.master_nodes.len();
        self.pattern
            .scatter_element(&self.fixed, nr, d, ent, grad, hval);
    }
}

/// The whole shell's stability at an expanded sector state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FullStability {
    /// the full unshifted Hessian is positive definite
    pub stable: bool,
    /// where not: the lowest eigenvalue (lumped metric) and its mode's azimuthal number
    pub lowest: Option<(f64, Option<usize>)>,
}

const BLOCK: usize = 2048;

impl EnergyProblem for CyclicModel {
    fn ndof(&self) -> usize {
        self.x_ref.len()
    }
    fn n_nodes(&self) -> usize {
        self.master_nodes.len()
    }
    fn fixed(&self) -> &[bool] {
        &self.fixed
    }
    fn pattern(&self) -> &Pattern {
        &self.pattern
    }
    fn energy(&self, q: &[f64]) -> (f64, f64) {
        let x = self.expand(q);
        let full = &self.full;
        let p = full.pressure;
        let m = self.sectors() as f64;
        let [mut e, mut mag] = ordered_sum(self.master_faces.len(), |k| {
            let (wm, wb, v) = full.face_terms(&x, self.master_faces[k]);
            [
                m * (wm + wb - p * v),
                m * (wm.abs() + wb.abs() + (p * v).abs()),
            ]
        });
        if let Some(tip) = &full.tip {
            for (r, &i) in self.master_nodes.iter().enumerate() {
                if let Some((w, _, _)) = tip.node_terms([x[3 * i], x[3 * i + 1], x[3 * i + 2]]) {
                    e += self.orbit[r] * w;
                    mag += self.orbit[r] * w;
                }
            }
        }
        for (i, f) in &full.point_loads {
            let w = f[0] * x[3 * i] + f[1] * x[3 * i + 1] + f[2] * x[3 * i + 2];
            e -= w;
            mag += w.abs();
        }
        (e, mag)
    }
    fn assemble(&self, q: &[f64], grad: &mut [f64], hval: &mut [f64]) -> (f64, f64) {
        grad.iter_mut().for_each(|g| *g = 0.0);
        hval.iter_mut().for_each(|h| *h = 0.0);
        let x = self.expand(q);
        let mut energy = 0.0;
        for chunk in self.master_faces.chunks(BLOCK) {
            let block: Vec<_> = chunk
                .par_iter()
                .with_min_len(32)
                .map(|&f| self.reduced_element(&x, f))
                .collect();
            for (d, ent) in &block {
                energy += d.e;
                self.scatter(d, ent, grad, hval);
            }
        }
        let full = &self.full;
        let nr = self.master_nodes.len();
        for (i, f) in &full.point_loads {
            let r = self.node_class[*i].0;
            for c in 0..3 {
                grad[3 * r + c] -= f[c];
                energy -= f[c] * q[3 * r + c];
            }
        }
        if let Some(tip) = &full.tip {
            for r in 0..nr {
                let w = self.orbit[r];
                if let Some((e, g, h)) = tip.node_terms([q[3 * r], q[3 * r + 1], q[3 * r + 2]]) {
                    // the penalty is axisymmetric: every image of the master contributes
                    // R^{-s} g(R^s q) = g(q), and likewise for the Hessian
                    energy += w * e;
                    for a in 0..3 {
                        grad[3 * r + a] += w * g[a];
                        for b in a..3 {
                            if !self.fixed[3 * r + a] && !self.fixed[3 * r + b] {
                                hval[self.pattern.pos(nr, r, a, r, b)] += w * h[a][b];
                            }
                        }
                    }
                }
            }
        }
        let mean = self.pattern.fill_fixed_diagonal(&self.fixed, hval);
        (energy, mean)
    }
    fn nested_dissection_order(&self) -> Vec<usize> {
        let coords = self.full.entity_coords();
        let nn = self.full.n_nodes();
        let mut c: Vec<[f64; 3]> = self.master_nodes.iter().map(|&i| coords[i]).collect();
        c.extend(self.master_edges.iter().map(|&e| coords[nn + e]));
        crate::pattern::nested_dissection(&c, &self.pattern.entity_adjacency(), nr_of(self))
    }
    fn reference_node(&self, i: usize) -> [f64; 3] {
        self.full.mesh.nodes[self.master_nodes[i]]
    }
}

fn nr_of(m: &CyclicModel) -> usize {
    m.master_nodes.len()
}

#[cfg(test)]
mod tests;
