//! The rotation by 2π/m about the axis as index maps of a ring mesh onto itself.

use crate::mesh::Mesh;
use crate::shell::{Topology, NONE};
use std::collections::HashMap;

/// The rotation by 2π/m as a map of a mesh onto itself, by index.
#[derive(Clone, Debug)]
pub struct CyclicSymmetry {
    /// m
    pub sectors: usize,
    /// image of each node
    pub node_image: Vec<usize>,
    /// image of each face (with the same vertex order up to a cyclic shift)
    pub face_image: Vec<usize>,
    /// image of each edge
    pub edge_image: Vec<usize>,
    /// +1 where the image edge keeps the stored direction, −1 where it reverses it
    pub edge_sign: Vec<f64>,
}

/// The rotation by `k` times 2π/m about z.
pub fn rotation(m: usize, k: usize) -> [[f64; 3]; 3] {
    let a = 2.0 * std::f64::consts::PI * (k % m) as f64 / m as f64;
    let (s, c) = a.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}

pub(super) fn apply(r: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2])
}

impl CyclicSymmetry {
    /// The rotation by 2π/m on a ring mesh: node `i` of ring `k` goes to node
    /// `i + n_k/m (mod n_k)`. Errors (one line) where m < 2, a ring's count is not a
    /// multiple of m, or the rotation does not map positions, faces or edges onto the mesh.
    pub fn new(mesh: &Mesh, topo: &Topology, m: usize) -> Result<Self, String> {
        if m < 2 {
            return Err(format!(
                "symmetry.sectors = {m}: the cyclic symmetry needs m >= 2 sectors"
            ));
        }
        let n = mesh.nodes.len();
        let mut node_image = vec![NONE; n];
        for (k, ring) in mesh.rings.iter().enumerate() {
            let nk = ring.len();
            if nk == 1 {
                node_image[ring[0]] = ring[0];
                continue;
            }
            if nk % m != 0 {
                return Err(format!(
                    "symmetry.sectors = {m}: ring {k} has {nk} nodes, not a multiple of {m} (build the mesh for these sectors)"
                ));
            }
            for i in 0..nk {
                node_image[ring[i]] = ring[(i + nk / m) % nk];
            }
        }
        let r1 = rotation(m, 1);
        let tol = 1e-9 * mesh.radius;
        for i in 0..n {
            let (p, q) = (apply(&r1, mesh.nodes[i]), mesh.nodes[node_image[i]]);
            let d = (0..3).map(|c| (p[c] - q[c]).powi(2)).sum::<f64>().sqrt();
            if node_image[i] == NONE || d > tol {
                return Err(format!(
                    "symmetry.sectors = {m}: node {i} is not mapped onto a node by the rotation 2π/{m} (mesh not {m}-fold symmetric)"
                ));
            }
        }
        let mut face_of: HashMap<[usize; 3], usize> = HashMap::new();
        for (f, t) in mesh.tris.iter().enumerate() {
            let mut key = *t;
            key.sort_unstable();
            face_of.insert(key, f);
        }
        let mut face_image = vec![0; mesh.tris.len()];
        for (f, t) in mesh.tris.iter().enumerate() {
            let img = t.map(|v| node_image[v]);
            let mut key = img;
            key.sort_unstable();
            let g = *face_of.get(&key).ok_or_else(|| {
                format!("symmetry.sectors = {m}: face {f} has no image face (mesh not {m}-fold symmetric)")
            })?;
            let u = mesh.tris[g];
            let shifted = (0..3).any(|s| (0..3).all(|i| u[(i + s) % 3] == img[i]));
            if !shifted {
                return Err(format!(
                    "symmetry.sectors = {m}: face {f}'s image is reversed"
                ));
            }
            face_image[f] = g;
        }
        let edge_of: HashMap<[usize; 2], usize> = topo
            .edges
            .iter()
            .enumerate()
            .map(|(e, ed)| (*ed, e))
            .collect();
        let mut edge_image = vec![0; topo.edges.len()];
        let mut edge_sign = vec![0.0; topo.edges.len()];
        for (e, ed) in topo.edges.iter().enumerate() {
            let (a, b) = (node_image[ed[0]], node_image[ed[1]]);
            let key = [a.min(b), a.max(b)];
            edge_image[e] = *edge_of
                .get(&key)
                .ok_or_else(|| format!("symmetry.sectors = {m}: edge {e} has no image edge"))?;
            edge_sign[e] = if a < b { 1.0 } else { -1.0 };
        }
        Ok(CyclicSymmetry {
            sectors: m,
            node_image,
            face_image,
            edge_image,
            edge_sign,
        })
    }
}
