//! Discrete thin-shell energy: St Venant–Kirchhoff membrane + mid-edge-normal bending,
//! and the pressure potential.
//!
//! # Model (Koiter shell; mid-edge normals with an angle per edge)
//! For each triangle `f` with vertices `v0,v1,v2` (CCW from outside) and edge `i` opposite
//! `v_i` (`e_0 = v2−v1`, `e_1 = v0−v2`, `e_2 = v1−v0`, traversed by `f` in that direction),
//! the first fundamental form in the barycentric parameters `(u¹,u²)` with
//! `x = v0 + u¹(v1−v0) + u²(v2−v0)` is `a = [e_2·e_2, −e_2·e_1; −e_2·e_1, e_1·e_1]`.
//!
//! The second fundamental form uses one unit *mid-edge normal* `m_i` per edge, perpendicular
//! to the edge and interpolated by the Crouzeix–Raviart functions `1 − 2λ_i`, which gives
//! `b(e_i, e_i) = 2 (m_{i+1} − m_{i+2})·e_i`, hence `b11 = b(e_2,e_2)`, `b22 = b(e_1,e_1)`,
//! `b12 = (b11 + b22 − b(e_0,e_0))/2`
//! (Grinspun, Gingold, Reisman & Zorin, *Computing discrete shape operators on general
//! meshes*, Comput. Graph. Forum 25, 2006; Weischedel, PhD thesis, Göttingen 2012;
//! Chen, Wen, Wang & Vouga, libshell, `MidedgeAngleSinFormulation`).
//! In the frame of face `f`, `m_i = cos ψ n_f + sin ψ t_i` with `t_i = ê_i × n_f` the in-plane
//! outward edge normal, so that `m_i·e_j = sin ψ (t_i·e_j)` for `j ≠ i`. The angle is
//! `ψ = α/2 + s θ_e`: `α` is the dihedral angle from `n_f` to the neighbour's normal
//! (`α = 0` on a boundary edge), `θ_e` is a degree of freedom of the edge (the rotation of the
//! mid-edge normal away from the average of the two face normals, about the global edge
//! direction from the lower to the higher node index) and `s = ±1` the orientation of `f`'s
//! traversal relative to it. With `θ_e ≡ 0` this is libshell's `MidedgeAverage`, which is
//! *not* consistent on irregular meshes (the shape operator of a sphere mesh has O(1) errors,
//! we measured up to 40 % on ring meshes); the extra angle makes the formulation consistent
//! (Grinspun et al. 2006). In the reference state `θ̄_e` is chosen so that `m_e` is the
//! exact sphere normal at the edge midpoint; then `ā⁻¹ b̄ → I/R` as `h → 0` (tested).
//! A clamped edge holds its nodes and its edge angles fixed; a pinned or free edge leaves the
//! angles free.
//!
//! Energy per triangle (reference area `Ā = ½√det ā`, plane-stress Lamé constants
//! `λ = Eν/(1−ν²)`, `μ = E/(2(1+ν))`), with `M = ½ ā⁻¹(a − ā)` and `K = ā⁻¹(b − b̄)`:
//! `W = Ā [ t (λ/2 tr²M + μ tr M²) + t³/12 (λ/2 tr²K + μ tr K²) ]`
//! (Koiter 1966; Ciarlet, *An introduction to differential geometry with applications to
//! elasticity*, 2005, ch. 4; libshell `StVKMaterial`). The stress-free state is the reference
//! mesh, i.e. the sphere of radius R.
//!
//! Pressure: potential `−p V` with `V = Σ_f v0·(v1×v2)/6` the volume swept from the sphere
//! centre (the origin). With the cap edge held fixed the load is conservative and the Hessian
//! symmetric.
//!
//! # Degree-of-freedom order of an element
//! The stencil of face `f` is `[v0, v1, v2, w0, w1, w2]` where `w_i` is the vertex opposite
//! edge `i` in the neighbouring face (absent on a boundary edge), plus its three edges. Its
//! 21 local DOFs are `[x,y,z of v0, x,y,z of v1, …, x,y,z of w2, θ of edge 0, 1, 2]`.
//! Internally each mid-edge quantity is differentiated with respect to the 13 DOFs
//! `[v0,v1,v2,w_i,θ_i]` and the chain rule is applied once per face ([`crate::element`]).

use crate::jet::{v3, Real};
use std::collections::HashMap;

/// Marks an absent stencil vertex.
pub const NONE: usize = usize::MAX;

/// Number of local DOFs of an element.
pub const NDOF: usize = 21;

/// Isotropic linear-elastic material and thickness.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Young's modulus E \[Pa\]
    pub young: f64,
    /// Poisson ratio ν
    pub poisson: f64,
    /// thickness t \[m\]
    pub thickness: f64,
}

impl Material {
    /// Stretching stiffness Y = E t.
    pub fn stretching(&self) -> f64 {
        self.young * self.thickness
    }
    /// Bending stiffness B = E t³ / (12 (1 − ν²)).
    pub fn bending(&self) -> f64 {
        self.young * self.thickness.powi(3) / (12.0 * (1.0 - self.poisson * self.poisson))
    }
    /// Plane-stress Lamé constants (λ, μ).
    pub fn lame(&self) -> (f64, f64) {
        let (e, nu) = (self.young, self.poisson);
        (e * nu / (1.0 - nu * nu), e / (2.0 * (1.0 + nu)))
    }
}

/// Reference (stress-free) data of one triangle.
#[derive(Clone, Copy, Debug)]
pub struct FaceRef {
    /// inverse of the reference first fundamental form
    pub abar_inv: [[f64; 2]; 2],
    /// reference a11, a12, a22
    pub abar: [f64; 3],
    /// reference b11, b12, b22
    pub bbar: [f64; 3],
    /// reference area
    pub area: f64,
}

/// Connectivity of the shell.
#[derive(Clone, Debug)]
pub struct Topology {
    /// `[v0,v1,v2,w0,w1,w2]` per face (`NONE` for an absent `w_i`)
    pub stencils: Vec<[usize; 6]>,
    /// edges as (lower, higher) node index
    pub edges: Vec<[usize; 2]>,
    /// edge index of edge i (opposite v_i) of each face
    pub face_edges: Vec<[usize; 3]>,
    /// +1 if the face traverses its edge i from the lower to the higher node, else −1
    pub face_edge_sign: Vec<[f64; 3]>,
    /// number of faces adjacent to each edge (1 on a boundary)
    pub edge_valence: Vec<u8>,
}

impl Topology {
    /// Builds stencils and edges from triangles.
    pub fn new(tris: &[[usize; 3]]) -> Self {
        let mut edge_id: HashMap<(usize, usize), usize> = HashMap::new();
        let mut edges = Vec::new();
        let mut edge_faces: Vec<Vec<(usize, usize)>> = Vec::new();
        let mut face_edges = vec![[0usize; 3]; tris.len()];
        let mut face_edge_sign = vec![[0.0f64; 3]; tris.len()];
        for (f, t) in tris.iter().enumerate() {
            for i in 0..3 {
                let (a, b) = (t[(i + 1) % 3], t[(i + 2) % 3]);
                let key = (a.min(b), a.max(b));
                let id = *edge_id.entry(key).or_insert_with(|| {
                    edges.push([key.0, key.1]);
                    edge_faces.push(Vec::new());
                    edges.len() - 1
                });
                edge_faces[id].push((f, i));
                face_edges[f][i] = id;
                face_edge_sign[f][i] = if a < b { 1.0 } else { -1.0 };
            }
        }
        let mut stencils: Vec<[usize; 6]> = tris
            .iter()
            .map(|t| [t[0], t[1], t[2], NONE, NONE, NONE])
            .collect();
        for list in &edge_faces {
            if list.len() == 2 {
                let ((f, i), (g, j)) = (list[0], list[1]);
                stencils[f][3 + i] = tris[g][j];
                stencils[g][3 + j] = tris[f][i];
            }
        }
        let edge_valence = edge_faces.iter().map(|l| l.len() as u8).collect();
        Topology {
            stencils,
            edges,
            face_edges,
            face_edge_sign,
            edge_valence,
        }
    }
}

#[inline]
pub(crate) fn unit_normal<T: Real>(x0: [T; 3], x1: [T; 3], x2: [T; 3]) -> [T; 3] {
    v3::normalize(v3::cross(v3::sub(x1, x0), v3::sub(x2, x0)))
}

/// `sin ψ` and the in-plane edge normal `t_i` for mid-edge normal `i` of the face
/// `(x0,x1,x2)` (see module doc); `w` is the opposite vertex across edge `i` if any,
/// `theta` the edge angle times its orientation sign.
#[inline]
pub(crate) fn midedge<T: Real>(
    x: [[T; 3]; 3],
    nf: [T; 3],
    i: usize,
    w: Option<[T; 3]>,
    theta: T,
) -> (T, [T; 3]) {
    let e = v3::sub(x[(i + 2) % 3], x[(i + 1) % 3]);
    let t = v3::normalize(v3::cross(e, nf));
    let (c2, s2) = match w {
        Some(w) => {
            let ng = unit_normal(x[(i + 2) % 3], x[(i + 1) % 3], w);
            let ca = v3::dot(ng, nf);
            let sa = v3::dot(ng, t);
            let c2 = ((ca + 1.0) * 0.5).sqrt();
            (c2, sa / (c2 * 2.0))
        }
        None => (T::cst(1.0), T::cst(0.0)),
    };
    (s2 * theta.cos() + c2 * theta.sin(), t)
}

/// Fundamental-form quantities `[a11, a12, a22, b11, b12, b22]` of a face from its stencil
/// positions `x` (entries 3..6 ignored where `has[i]` is false) and signed edge angles
/// `theta[i] = s_i θ_{e_i}`.
pub fn forms<T: Real>(x: &[[T; 3]; 6], has: [bool; 3], theta: [T; 3]) -> [T; 6] {
    let xf = [x[0], x[1], x[2]];
    let nf = unit_normal(x[0], x[1], x[2]);
    let e: [[T; 3]; 3] = std::array::from_fn(|i| v3::sub(x[(i + 2) % 3], x[(i + 1) % 3]));
    let mut me = [[T::cst(0.0); 3]; 3]; // me[j][i] = m_j · e_i
    for j in 0..3 {
        let w = if has[j] { Some(x[3 + j]) } else { None };
        let (sp, t) = midedge(xf, nf, j, w, theta[j]);
        for i in 0..3 {
            if i != j {
                me[j][i] = sp * v3::dot(t, e[i]);
            }
        }
    }
    let beta: [T; 3] = std::array::from_fn(|i| (me[(i + 1) % 3][i] - me[(i + 2) % 3][i]) * 2.0);
    let a11 = v3::dot(e[2], e[2]);
    let a22 = v3::dot(e[1], e[1]);
    let a12 = -v3::dot(e[2], e[1]);
    [
        a11,
        a12,
        a22,
        beta[2],
        (beta[1] + beta[2] - beta[0]) * 0.5,
        beta[1],
    ]
}

/// `λ/2 tr²(X) + μ tr(X²)` for the mixed tensor `X = ā⁻¹ S`, `S = [s11, s12, s22]`.
#[inline]
fn stvk_density<T: Real>(ainv: &[[f64; 2]; 2], s: [T; 3], lam: f64, mu: f64) -> T {
    let x11 = s[0] * ainv[0][0] + s[1] * ainv[0][1];
    let x12 = s[1] * ainv[0][0] + s[2] * ainv[0][1];
    let x21 = s[0] * ainv[1][0] + s[1] * ainv[1][1];
    let x22 = s[1] * ainv[1][0] + s[2] * ainv[1][1];
    let tr = x11 + x22;
    let tr2 = x11 * x11 + x12 * x21 * 2.0 + x22 * x22;
    tr * tr * (0.5 * lam) + tr2 * mu
}

/// Membrane and bending energy of one face from its fundamental forms `s`.
#[inline]
pub fn face_energy_from_forms<T: Real>(s: [T; 6], r: &FaceRef, mat: &Material) -> (T, T) {
    let (lam, mu) = mat.lame();
    let t = mat.thickness;
    let m = [
        (s[0] + (-r.abar[0])) * 0.5,
        (s[1] + (-r.abar[1])) * 0.5,
        (s[2] + (-r.abar[2])) * 0.5,
    ];
    let k = [
        s[3] + (-r.bbar[0]),
        s[4] + (-r.bbar[1]),
        s[5] + (-r.bbar[2]),
    ];
    let wm = stvk_density(&r.abar_inv, m, lam, mu) * (t * r.area);
    let wb = stvk_density(&r.abar_inv, k, lam, mu) * (t * t * t / 12.0 * r.area);
    (wm, wb)
}

/// Reference data of a face from its reference stencil positions and signed edge angles.
pub fn face_ref(x: &[[f64; 3]; 6], has: [bool; 3], theta: [f64; 3]) -> FaceRef {
    let s = forms(x, has, theta);
    let det = s[0] * s[2] - s[1] * s[1];
    FaceRef {
        abar_inv: [[s[2] / det, -s[1] / det], [-s[1] / det, s[0] / det]],
        abar: [s[0], s[1], s[2]],
        bbar: [s[3], s[4], s[5]],
        area: 0.5 * det.sqrt(),
    }
}

/// Signed reference angle `s θ̄` of mid-edge normal `i` of a face such that the mid-edge
/// normal is the sphere normal `normalize(midpoint)` (sphere centred at the origin).
pub fn reference_edge_angle(x: &[[f64; 3]; 6], has: [bool; 3], i: usize) -> f64 {
    let (a, b) = (x[(i + 1) % 3], x[(i + 2) % 3]);
    edge_angle_toward(x, has, i, v3::normalize(v3::add(a, b)))
}

/// Signed angle `s θ` of mid-edge normal `i` of the face of stencil `x` such that the
/// mid-edge normal `m_i = cos ψ n_f + sin ψ t_i`, `ψ = α/2 + s θ`, is the unit vector of the
/// plane normal to the edge nearest to `target` (`ψ = atan2(target·t_i, target·n_f)`).
pub fn edge_angle_toward(x: &[[f64; 3]; 6], has: [bool; 3], i: usize, target: [f64; 3]) -> f64 {
    let (a, b) = (x[(i + 1) % 3], x[(i + 2) % 3]);
    let nf = unit_normal(x[0], x[1], x[2]);
    let e = v3::sub(b, a);
    let t = v3::normalize(v3::cross(e, nf));
    let rhat = target;
    let psi = v3::dot(rhat, t).atan2(v3::dot(rhat, nf));
    let half = if has[i] {
        let ng = unit_normal(b, a, x[3 + i]);
        0.5 * v3::dot(ng, t).atan2(v3::dot(ng, nf))
    } else {
        0.0
    };
    psi - half
}

/// Elastic energy (membrane, bending) of one face, value only.
pub fn face_elastic_energy(
    x: &[[f64; 3]; 6],
    has: [bool; 3],
    theta: [f64; 3],
    r: &FaceRef,
    mat: &Material,
) -> (f64, f64) {
    face_energy_from_forms(forms(x, has, theta), r, mat)
}

/// Swept volume of one face, `v0·(v1×v2)/6`, generic.
#[inline]
pub fn face_volume<T: Real>(x0: [T; 3], x1: [T; 3], x2: [T; 3]) -> T {
    v3::dot(x0, v3::cross(x1, x2)) * (1.0 / 6.0)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::mesh::{Mesh, Sizing};

    pub(crate) fn stencil_x(m_nodes: &[[f64; 3]], st: &[usize; 6]) -> ([[f64; 3]; 6], [bool; 3]) {
        let has = [st[3] != NONE, st[4] != NONE, st[5] != NONE];
        let x = std::array::from_fn(|k| {
            if st[k] == NONE {
                [0.0; 3]
            } else {
                m_nodes[st[k]]
            }
        });
        (x, has)
    }

    fn shape_err(r: f64, h: f64, radial: bool) -> f64 {
        let m = Mesh::sphere(r, &Sizing::uniform(h));
        let topo = Topology::new(&m.tris);
        let mut err: f64 = 0.0;
        for st in &topo.stencils {
            let (x, has) = stencil_x(&m.nodes, st);
            let th = if radial {
                std::array::from_fn(|i| reference_edge_angle(&x, has, i))
            } else {
                [0.0; 3]
            };
            let fr = face_ref(&x, has, th);
            let (b, ai) = (fr.bbar, fr.abar_inv);
            let s11 = ai[0][0] * b[0] + ai[0][1] * b[1];
            let s12 = ai[0][0] * b[1] + ai[0][1] * b[2];
            let s22 = ai[1][0] * b[1] + ai[1][1] * b[2];
            err = err
                .max((s11 * r - 1.0).abs())
                .max((s22 * r - 1.0).abs())
                .max((s12 * r).abs());
        }
        err
    }

    /// With the reference edge angles the discrete shape operator ā⁻¹b̄ of a sphere mesh
    /// tends to I/R as O(h²); with zero angles (MidedgeAverage) it does not converge.
    #[test]
    fn shape_operator_of_sphere_converges_to_identity_over_r() {
        let r = 2.0;
        let e: Vec<f64> = [0.2, 0.1, 0.05]
            .iter()
            .map(|&h| shape_err(r, h, true))
            .collect();
        assert!(e[2] < 1e-2, "{e:?}");
        assert!(e[0] / e[1] > 3.0 && e[1] / e[2] > 3.0, "{e:?}");
        assert!(shape_err(r, 0.05, false) > 0.05);
    }
}
