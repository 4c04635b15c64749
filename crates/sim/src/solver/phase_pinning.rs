//! Phase pinning: Newton on the wrinkled branch with the azimuthal phase of the pattern held.
//!
//! **Why.** The reference shell, the pressure, the clamped edge and the point indenter on the
//! axis are all invariant under rotations about the axis e_z. A wrinkled state x(X) (X the
//! reference position) therefore has a one-parameter family of copies, the pattern turned
//! by φ *relative to the material*: x_φ(X) = R_φ x(R_{−φ} X). On the continuum E(x_φ) = E(x)
//! for every φ, so the Hessian at a wrinkled equilibrium has the zero mode
//!
//!   T(x) = d x_φ/dφ |₀ = e_z × x − (∇_X x)(e_z × X),
//!
//! the pattern's azimuthal derivative (zero for an axisymmetric x, since then
//! x(R_φ X) = R_φ x(X)). On the ring mesh the invariance survives only for the mesh's own
//! discrete rotations; the energy along φ is a tiny periodic "lattice" ripple, the
//! eigenvalue along T is tiny and of either sign, and Newton's steps drift along T (issue 10,
//! series s5: at τ = 177, Δ ≈ 3.95, 50 iterations with the pattern turning from iteration to
//! iteration and the residual stuck at 1e-4…3e-6).
//!
//! **The constraint.** With x₀ the start of a solve and T₀ = T(x₀), Newton solves
//! min E(x) subject to c(x) = ⟨x − x₀, T₀⟩ = 0, i.e. the KKT system
//! g(x) = λ T₀, c(x) = 0, by the bordered step
//!
//!   [H T₀; T₀ᵀ 0] [d; −μ] = [−g; −c]:  d = z + μ w,  z = −H⁻¹g,  w = H⁻¹T₀,
//!   μ = −(c + ⟨T₀, z⟩)/⟨T₀, w⟩   ([`PhasePin::project`]),
//!
//! the minimizer of the quadratic model on the linearized constraint ⟨T₀, d⟩ = −c. It costs one extra solve with the factor already held (the Schur complement of the one
//! extra row is the scalar ⟨T₀, H⁻¹T₀⟩). With the factor P of an earlier Hessian the same
//! projection is the constraint preconditioner of projected PCG (Gould, Hribar & Nocedal,
//! SIAM J. Sci. Comput. 23, 2001), so the inexact Newton directions stay on the constraint.
//!
//! **Why the pinned state is an equilibrium of the unpinned problem.** Differentiating
//! E(x_φ) = E(x) in φ gives ⟨g(x), T(x)⟩ = 0 at *every* x. At the pinned solution
//! g = λ T₀, so λ ⟨T₀, T(x)⟩ = 0, and since x is near x₀, ⟨T₀, T(x)⟩ ≈ |T₀|² > 0: λ = 0
//! and g = 0. On the mesh ⟨g, T⟩ = dE/dφ is the lattice torque, not zero: the multiplier
//! λ = ⟨g, T₀⟩/|T₀|² is what is left of the unconstrained residual, and the solver reports
//! max |λ T₀| relative to the force scale ([`NewtonStats::pin_force`]).
//!
//! **Stability under pinning.** The constrained minimum is stable iff the Hessian is positive
//! definite on T₀⊥. By the inertia additivity of the Schur complement (Haynsworth), the
//! bordered matrix K has In(K) = In(H) + In(−⟨T₀, H⁻¹T₀⟩) and In(K) = In(Zᵀ H Z) + (1, 1),
//! so Zᵀ H Z ≻ 0 iff H ≻ 0, or H has exactly one negative eigenvalue and ⟨T₀, H⁻¹T₀⟩ < 0
//! (the negative one lies along the pinned rotation). [`Newton::solve_pinned`] checks the
//! second case with an LDLᵀ factorization's pivot signs (Sylvester's law of inertia).

use crate::model::ShellModel;

/// The constraint ⟨x − x₀, T₀⟩ = 0 of one pinned solve.
#[derive(Clone, Debug)]
pub struct PhasePin {
    /// the generator T₀ (zero at fixed DOFs and edge angles)
    t: Vec<f64>,
    /// |T₀|²
    tt: f64,
    /// the state x₀ the phase is held at
    x0: Vec<f64>,
}

impl PhasePin {
    /// The pin at the state `x` (its pattern's rotation generator, [`rotation_generator`]);
    /// `None` where the generator vanishes (an axisymmetric state has no phase to hold).
    pub fn at(model: &ShellModel, x: &[f64]) -> Option<Self> {
        let t = rotation_generator(model, x);
        let tt = dot(&t, &t);
        (tt > 0.0 && tt.is_finite()).then(|| PhasePin {
            t,
            tt,
            x0: x.to_vec(),
        })
    }

    /// The generator T₀.
    pub fn generator(&self) -> &[f64] {
        &self.t
    }

    /// The least-squares multiplier λ = ⟨g, T₀⟩/|T₀|² (exact at a pinned equilibrium,
    /// where g = λ T₀).
    pub fn multiplier(&self, grad: &[f64]) -> f64 {
        dot(grad, &self.t) / self.tt
    }

    /// `g − λ T₀` (the gradient on the constraint's tangent space), into `out`.
    pub fn projected_gradient(&self, grad: &[f64], out: &mut [f64]) -> f64 {
        let lambda = self.multiplier(grad);
        for (k, o) in out.iter_mut().enumerate() {
            *o = grad[k] - lambda * self.t[k];
        }
        lambda
    }

    /// The constraint's value c(x) = ⟨x − x₀, T₀⟩.
    pub fn violation(&self, x: &[f64]) -> f64 {
        self.t
            .iter()
            .zip(x.iter().zip(&self.x0))
            .map(|(t, (a, b))| t * (a - b))
            .sum()
    }

    /// The bordered step from the unconstrained one: `z` holds P⁻¹(−g) (P the factor held,
    /// of H or of a shifted or earlier H) and `w` holds P⁻¹T₀; afterwards
    /// z + ν w with ν = −(c + ⟨T₀, z⟩)/⟨T₀, w⟩, so that ⟨T₀, z⟩ = −c (the linearized
    /// constraint; c = 0 projects onto T₀⊥ in the P-metric). Returns ⟨T₀, w⟩ (the Schur
    /// complement), or `None` where it is zero or not finite.
    pub fn project(&self, w: &[f64], c: f64, z: &mut [f64]) -> Option<f64> {
        let tw = dot(&self.t, w);
        if tw == 0.0 || !tw.is_finite() {
            return None;
        }
        let nu = -(c + dot(&self.t, z)) / tw;
        for (zk, wk) in z.iter_mut().zip(w) {
            *zk += nu * wk;
        }
        Some(tw)
    }
}

/// The generator of the pattern's rotation relative to the material,
/// T(x) = e_z × x − (∇_X x)(e_z × X) at every node (module doc), zero at fixed DOFs and at
/// the edge angles, evaluated on the displacement u = x − X as T = e_z × u − (∇_X u)(e_z × X)
/// (the reference's own part, e_z × X − ∂_Θ X, is zero exactly and is not discretized).
/// ∇_X u is the P1 gradient on the reference triangles, averaged over the triangles about a
/// node with their areas as weights: T vanishes for the reference state and, to the
/// discretization error, for an axisymmetric state; on the wrinkled branch it is the azimuthal derivative of the
/// pattern, concentrated in the wrinkled zone. The nodal average is first-order accurate
/// (its error falls like h: 16 % of T at 16 elements per wavelength, test
/// `generator_is_the_azimuthal_derivative_of_the_pattern`); the pin needs only a T₀ with a
/// large projection on the true generator, and [`PhasePin::multiplier`] measures what the
/// constraint holds whatever T₀ is.
pub fn rotation_generator(model: &ShellModel, x: &[f64]) -> Vec<f64> {
    let nodes = &model.mesh.nodes;
    let nn = nodes.len();
    // area-weighted sums of ∇_X x_c (3 × 3 per node) and of the areas
    let mut grad = vec![[[0.0f64; 3]; 3]; nn];
    let mut area = vec![0.0f64; nn];
    for tri in &model.mesh.tris {
        let p = [nodes[tri[0]], nodes[tri[1]], nodes[tri[2]]];
        let e1 = sub(p[1], p[0]);
        let e2 = sub(p[2], p[0]);
        let n = cross(e1, e2);
        let twice_area = norm(n);
        if twice_area == 0.0 {
            continue;
        }
        let nh = [n[0] / twice_area, n[1] / twice_area, n[2] / twice_area];
        // ∇φ_i = n̂ × (p_k − p_j) / (2A), (i, j, k) cyclic
        let mut gphi = [[0.0; 3]; 3];
        for i in 0..3 {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let g = cross(nh, sub(p[k], p[j]));
            gphi[i] = [g[0] / twice_area, g[1] / twice_area, g[2] / twice_area];
        }
        // ∇x_c = Σ_i x_c(i) ∇φ_i
        let mut gx = [[0.0; 3]; 3];
        for c in 0..3 {
            for i in 0..3 {
                let v = x[3 * tri[i] + c] - p[i][c];
                for a in 0..3 {
                    gx[c][a] += v * gphi[i][a];
                }
            }
        }
        let w = 0.5 * twice_area;
        for &node in tri {
            area[node] += w;
            for c in 0..3 {
                for a in 0..3 {
                    grad[node][c][a] += w * gx[c][a];
                }
            }
        }
    }
    let mut t = vec![0.0; x.len()];
    for i in 0..nn {
        if area[i] == 0.0 {
            continue;
        }
        let ui = [x[3 * i] - nodes[i][0], x[3 * i + 1] - nodes[i][1]];
        let turn = [-nodes[i][1], nodes[i][0], 0.0]; // e_z × X
        let spin = [-ui[1], ui[0], 0.0]; // e_z × u
        for c in 0..3 {
            let d = 3 * i + c;
            if model.fixed[d] {
                continue;
            }
            let dx: f64 = (0..3).map(|a| grad[i][c][a] * turn[a]).sum::<f64>() / area[i];
            t[d] = spin[c] - dx;
        }
    }
    t
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{Mesh, Sizing};
    use crate::shell::Material;

    fn cap(h: f64) -> ShellModel {
        let mesh = Mesh::cap(1.0, 0.6, &Sizing::uniform(h), 0);
        let mat = Material {
            young: 1.0,
            poisson: 0.3,
            thickness: 0.01,
        };
        let mut m = ShellModel::new(mesh, mat, 0.0);
        let e = m.mesh.edge_ring();
        m.clamp_ring(e);
        m
    }

    /// The pattern x = X + A f(s) cos(mΘ) n̂ turned by φ relative to the material is
    /// X + A f(s) cos(m(Θ − φ)) n̂, so the exact generator is A m f(s) sin(mΘ) n̂; the
    /// discrete one converges to it under refinement (P1 gradients, second order where the
    /// mesh is smooth), and vanishes to round-off for a rigid rotation of the reference.
    #[test]
    fn generator_is_the_azimuthal_derivative_of_the_pattern() {
        let (a, m_az) = (1e-3, 6.0);
        let error = |h: f64| {
            let model = cap(h);
            let mut x = model.x_ref.clone();
            let mut exact = vec![0.0; x.len()];
            for (i, p) in model.mesh.nodes.iter().enumerate() {
                let s = p[2].clamp(-1.0, 1.0).acos();
                let theta = p[1].atan2(p[0]);
                let f = (std::f64::consts::PI * s / 0.6).sin().powi(2);
                for c in 0..3 {
                    x[3 * i + c] += a * f * (m_az * theta).cos() * p[c];
                    if !model.fixed[3 * i + c] {
                        exact[3 * i + c] = a * m_az * f * (m_az * theta).sin() * p[c];
                    }
                }
            }
            let t = rotation_generator(&model, &x);
            let diff: f64 = t.iter().zip(&exact).map(|(u, v)| (u - v).powi(2)).sum();
            let norm: f64 = exact.iter().map(|v| v * v).sum();
            (diff / norm).sqrt()
        };
        // measured: 0.71, 0.30, 0.16, 0.075 at h = 0.08, 0.04, 0.02, 0.01 (6 to 50
        // elements per wavelength at r = 0.3): first order
        let (coarse, fine) = (error(0.04), error(0.02));
        assert!(fine < 0.2, "{fine}");
        assert!(fine < 0.6 * coarse, "{coarse} → {fine}");
        // an axisymmetric displacement of the same size has (almost) no pattern to turn
        let model = cap(0.04);
        let mut x = model.x_ref.clone();
        let mut pattern = model.x_ref.clone();
        for (i, p) in model.mesh.nodes.iter().enumerate() {
            let s = p[2].clamp(-1.0, 1.0).acos();
            let theta = p[1].atan2(p[0]);
            let f = (std::f64::consts::PI * s / 0.6).sin().powi(2);
            for c in 0..3 {
                x[3 * i + c] += a * f * p[c];
                pattern[3 * i + c] += a * f * (m_az * theta).cos() * p[c];
            }
        }
        let size = |t: Vec<f64>| t.iter().map(|v| v * v).sum::<f64>().sqrt();
        let (axi, wrinkled) = (
            size(rotation_generator(&model, &x)),
            size(rotation_generator(&model, &pattern)),
        );
        // measured 3.8e-3: the P1 error on the ring stencils (the mesh imprint's level)
        assert!(axi < 1e-2 * wrinkled, "{axi} vs {wrinkled}");
        assert!(PhasePin::at(&model, &model.x_ref).is_none());
    }

    /// The bordered step satisfies the linearized constraint and is the minimizer of the
    /// quadratic model on it: for a diagonal SPD H (solved exactly), d = z + μ w has
    /// ⟨T₀, d⟩ = −c, and H d + g is parallel to T₀ (the KKT condition).
    #[test]
    fn bordered_step_is_the_constrained_minimizer() {
        let h = [2.0, 3.0, 5.0, 7.0];
        let g = [1.0, -2.0, 0.5, 3.0];
        let pin = PhasePin {
            t: vec![1.0, 1.0, -2.0, 0.5],
            tt: 6.25,
            x0: vec![0.0; 4],
        };
        let c = 0.3;
        let mut z: Vec<f64> = (0..4).map(|k| -g[k] / h[k]).collect();
        let w: Vec<f64> = (0..4).map(|k| pin.t[k] / h[k]).collect();
        pin.project(&w, c, &mut z).expect("Schur complement");
        assert!((dot(&pin.t, &z) + c).abs() < 1e-14);
        let kkt: Vec<f64> = (0..4).map(|k| h[k] * z[k] + g[k]).collect();
        let mu = kkt[0] / pin.t[0];
        for k in 0..4 {
            assert!((kkt[k] - mu * pin.t[k]).abs() < 1e-14, "{kkt:?}");
        }
    }
}
