//! A state of one ring mesh of a shell carried onto another mesh of the same shell (mesh
//! sequencing, or nested iteration: the loading path solved on a coarse mesh, its last state
//! the start of the solve on a fine one, [`crate::run::mesh_transfer`]).
//!
//! # Positions
//! Each node `X` of the new mesh (reference configuration) is located in the triangle
//! `(A, B, C)` of the old mesh that the ray from the sphere centre through `X` crosses, with
//! the homogeneous (spherical) barycentric coordinates `λ = [A B C]⁻¹ X`: `X = λ_A A + λ_B B +
//! λ_C C` holds exactly (`Σλ = 1 + O(h²/R²)`; `λ/Σλ` are the flat barycentric coordinates of
//! the ray's crossing point with the triangle's plane). The displacement is interpolated with
//! them, `u(X) = Σ λ_J u_J`, so a displacement linear in the reference position, `u = G X`
//! (the uniform inflation `εX`, an infinitesimal rotation, any homogeneous strain), is carried
//! exactly, and a smooth one with an error of second order in the old mesh size. (A quadratic
//! through each old triangle's six-node stencil was tried, session 9, against the old facets'
//! kinks: on the small cap of `tests/mesh_sequencing.rs` the carried solve then took 4
//! iterations and −0.027 J instead of 3 and −0.019 J, and on the 66.5k-node τ = 52.5 mesh from
//! the 18.7k one at Δ = 14 it descended −6.8 J in 50 iterations; left out.)
//!
//! # Edge angles
//! The new mesh's angle `θ_e` of each edge (the rotation of its mid-edge normal away from the
//! average of its two face normals, [`crate::shell`]) is chosen as the reference angle `θ̄_e`
//! is: so that the mid-edge normal `m_e` of the carried positions is the nearest unit vector,
//! normal to the edge, to a target normal `n*` at the edge midpoint
//! ([`crate::shell::edge_angle_toward`]). The target is the old mesh's own normal field: its
//! mid-edge normals `m_i` (of the old state, edge `i` opposite vertex `i` of the triangle)
//! interpolated with the Crouzeix–Raviart functions `1 − 2λ_i` of the discretization
//! ([`crate::shell`], module doc), `n* = normalize(Σ_i (1 − 2λ_i) m_i)`. At an old edge
//! midpoint `n* = m_i`: a mesh carried onto itself keeps its angles (to round-off), and the
//! reference state of one mesh lands on the reference angles of the other up to the
//! interpolation error of the normal field (second order).
//!
//! Fixed degrees of freedom are not written: the caller's state keeps its own boundary values.

use crate::jet::v3;
use crate::model::ShellModel;
use crate::shell::{edge_angle_toward, unit_normal};

/// Where a point lies in a ring mesh: the triangle and the homogeneous barycentric
/// coordinates of its vertices (`X = Σ λ_J X_J`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Location {
    /// triangle index
    pub tri: usize,
    /// coordinates of the triangle's vertices, in its order
    pub lambda: [f64; 3],
}

/// Point location in a ring mesh ([`crate::mesh`]): the triangles sorted into the bands
/// between consecutive rings, a point's band found from its geodesic distance to the north
/// pole (the rings are circles of latitude), the triangle the one of that band and its
/// neighbours whose smallest coordinate is largest; every triangle is tried where none of
/// those holds the point (within `1e-9`).
pub struct Locator<'a> {
    model: &'a ShellModel,
    bands: Vec<Vec<usize>>,
}

/// How far outside a triangle (smallest flat barycentric coordinate) a point may lie before
/// the whole mesh is searched: a node on the curved edge of a cap lies outside the chord of
/// the old mesh's edge by O(h²/R) of the edge (the interpolation then extrapolates slightly).
const OUTSIDE: f64 = -1e-9;

impl<'a> Locator<'a> {
    /// The locator of the reference mesh of `model`.
    pub fn new(model: &'a ShellModel) -> Self {
        let mesh = &model.mesh;
        let mut ring_of = vec![0usize; mesh.nodes.len()];
        for (k, r) in mesh.rings.iter().enumerate() {
            for &i in r {
                ring_of[i] = k;
            }
        }
        let n_bands = mesh.rings.len().max(1);
        let mut bands = vec![Vec::new(); n_bands];
        for (t, tri) in mesh.tris.iter().enumerate() {
            let k = tri.iter().map(|&i| ring_of[i]).min().unwrap_or(0);
            bands[k.min(n_bands - 1)].push(t);
        }
        Locator { model, bands }
    }

    /// Homogeneous barycentric coordinates of `p` in triangle `t` (`None` where the
    /// triangle faces away from `p`).
    fn coordinates(&self, t: usize, p: [f64; 3]) -> Option<[f64; 3]> {
        let nodes = &self.model.mesh.nodes;
        let [a, b, c] = self.model.mesh.tris[t].map(|i| nodes[i]);
        let det = v3::dot(a, v3::cross(b, c));
        if det <= 0.0 || v3::dot(p, unit_normal(a, b, c)) <= 0.0 {
            return None;
        }
        Some([
            v3::dot(p, v3::cross(b, c)) / det,
            v3::dot(a, v3::cross(p, c)) / det,
            v3::dot(a, v3::cross(b, p)) / det,
        ])
    }

    fn best_of<'b>(
        &self,
        tris: impl Iterator<Item = &'b usize>,
        p: [f64; 3],
    ) -> Option<(f64, Location)> {
        let mut best: Option<(f64, Location)> = None;
        for &t in tris {
            if let Some(l) = self.coordinates(t, p) {
                let sum = l[0] + l[1] + l[2];
                let worst = l.iter().fold(f64::INFINITY, |m, &v| m.min(v / sum));
                if best.as_ref().is_none_or(|b| worst > b.0) {
                    best = Some((worst, Location { tri: t, lambda: l }));
                }
            }
        }
        best
    }

    /// The triangle that the ray from the sphere centre through `p` crosses (or the nearest
    /// one, for a point beyond the mesh's edge) and `p`'s coordinates in it.
    pub fn locate(&self, p: [f64; 3]) -> Location {
        let mesh = &self.model.mesh;
        let r = v3::dot(p, p).sqrt();
        let s = mesh.radius * (p[2] / r).clamp(-1.0, 1.0).acos();
        let k = mesh.ring_s.partition_point(|&rs| rs <= s).saturating_sub(1);
        let lo = k.saturating_sub(1);
        let hi = (k + 1).min(self.bands.len() - 1);
        let near = self.bands[lo..=hi].iter().flatten();
        match self.best_of(near, p) {
            Some((worst, l)) if worst >= OUTSIDE => l,
            near => {
                let all = self.best_of(self.bands.iter().flatten(), p);
                match (near, all) {
                    (Some(a), Some(b)) => {
                        if b.0 > a.0 {
                            b.1
                        } else {
                            a.1
                        }
                    }
                    (a, b) => a.or(b).map(|x| x.1).unwrap_or(Location {
                        tri: 0,
                        lambda: [1.0, 0.0, 0.0],
                    }),
                }
            }
        }
    }
}

/// The unit mid-edge normal of edge `i` of face `f` in state `x`:
/// `m_i = cos ψ n_f + sin ψ t_i`, `ψ = α/2 + s θ` ([`crate::shell`], module doc).
fn midedge_normal(model: &ShellModel, x: &[f64], f: usize, i: usize) -> [f64; 3] {
    let (p, has, th) = model.stencil_state(x, f);
    let nf = unit_normal(p[0], p[1], p[2]);
    let (a, b) = (p[(i + 1) % 3], p[(i + 2) % 3]);
    let t = v3::normalize(v3::cross(v3::sub(b, a), nf));
    let half = if has[i] {
        let ng = unit_normal(b, a, p[3 + i]);
        0.5 * v3::dot(ng, t).atan2(v3::dot(ng, nf))
    } else {
        0.0
    };
    let psi = half + th[i];
    let (s, c) = psi.sin_cos();
    std::array::from_fn(|d| c * nf[d] + s * t[d])
}

/// How far the carried state's points lay outside the old mesh.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TransferReport {
    /// the smallest flat barycentric coordinate of a located point (0 inside, 1/3 at most;
    /// slightly negative for nodes on a cap's curved edge)
    pub worst_coordinate: f64,
}

/// Writes into `x_new` (the state of `new`, whose fixed degrees of freedom keep their
/// values) the state `x_old` of `old` carried over (see the module documentation).
pub fn carry_state(
    old: &ShellModel,
    x_old: &[f64],
    new: &ShellModel,
    x_new: &mut [f64],
) -> TransferReport {
    let loc = Locator::new(old);
    let mut worst = f64::INFINITY;
    let mut locate = |p: [f64; 3]| {
        let l = loc.locate(p);
        let sum: f64 = l.lambda.iter().sum();
        worst = l.lambda.iter().fold(worst, |m, &v| m.min(v / sum));
        l
    };
    let u_old = |i: usize, c: usize| x_old[3 * i + c] - old.x_ref[3 * i + c];
    let nn = new.n_nodes();
    for i in 0..nn {
        let p = new.mesh.nodes[i];
        let l = locate(p);
        let tri = old.mesh.tris[l.tri];
        for c in 0..3 {
            let d = 3 * i + c;
            if !new.fixed[d] {
                let u: f64 = (0..3).map(|j| l.lambda[j] * u_old(tri[j], c)).sum();
                x_new[d] = new.x_ref[d] + u;
            }
        }
    }
    // the old mid-edge normals, one per edge
    let mut m_old = vec![[0.0; 3]; old.topo.edges.len()];
    let mut set = vec![false; m_old.len()];
    for f in 0..old.mesh.tris.len() {
        for i in 0..3 {
            let e = old.topo.face_edges[f][i];
            if !set[e] {
                set[e] = true;
                m_old[e] = midedge_normal(old, x_old, f, i);
            }
        }
    }
    let mut done = vec![false; new.topo.edges.len()];
    for f in 0..new.mesh.tris.len() {
        for i in 0..3 {
            let e = new.topo.face_edges[f][i];
            if done[e] {
                continue;
            }
            done[e] = true;
            let d = new.edge_dof(e);
            if new.fixed[d] {
                continue;
            }
            let [a, b] = new.topo.edges[e].map(|v| new.mesh.nodes[v]);
            let l = locate(v3::add(a, b));
            let sum: f64 = l.lambda.iter().sum();
            let oe = old.topo.face_edges[l.tri];
            let mut n = [0.0; 3];
            for j in 0..3 {
                let w = 1.0 - 2.0 * l.lambda[j] / sum;
                for c in 0..3 {
                    n[c] += w * m_old[oe[j]][c];
                }
            }
            let (p, has, _) = new.stencil_state(x_new, f);
            x_new[d] =
                new.topo.face_edge_sign[f][i] * edge_angle_toward(&p, has, i, v3::normalize(n));
        }
    }
    TransferReport {
        worst_coordinate: worst,
    }
}

#[cfg(test)]
mod tests;
