//! The shell as a [`Landscape`] for [`crate::dynamic_relaxation`]: the total energy and its
//! gradient from [`crate::dual`] (no Hessian per step), and a mass from the Hessian at the
//! start state.
//!
//! Mass ([`MassMatrix`]): the shell's DOFs mix lengths and edge angles and its stiffnesses
//! span many decades (membrane against bending, element size against the cap), so an
//! identity mass would need a time step set by the stiffest element and millions of steps.
//! * [`MassMatrix::Hessian`]: `M = H(x₀) + μ |diag H(x₀)|` with the smallest relative
//!   shift `μ` of a decade ladder from 1e-4 that makes it positive definite (relative, so
//!   that the soft edge-angle DOFs are not made heavy by the shift of the stiff coordinates),
//!   factorized once (the fictitious dynamics is then a "heavy-ball" preconditioned by the
//!   start Hessian: at `x₀` every mode has frequency 1 whatever its stiffness);
//! * [`MassMatrix::Diagonal`]: `M = |diag H(x₀)|` (Jacobi; cheap, but the mass-normalized
//!   frequencies still spread over the spectrum of `D⁻¹H`, so much smaller steps).
//!
//! The residual is Newton's ([`crate::solver::NewtonOptions`]): max |force| over the free
//! DOFs relative to the force scale, edge-angle moments divided by the moment arm.

use crate::dual::energy_gradient;
use crate::dynamic_relaxation::Landscape;
use crate::model::ShellModel;
use crate::modes::symmetric_product;
use crate::solver::{Factorizer, NewtonOptions};

/// The mass of the fictitious dynamics (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MassMatrix {
    /// the Hessian at the given state, factorized; if indefinite, shifted by μ|diag H|
    Hessian,
    /// the same, but shifted uniformly, `H + μ I` with `μ` on Newton's ladder (decades from
    /// 1e-8 of the mean diagonal): the soft edge-angle DOFs become heavy
    HessianUniformShift,
    /// the absolute Hessian diagonal at the start
    Diagonal,
}

/// A shell model with its mass for dynamic relaxation.
pub struct ShellLandscape<'a> {
    model: &'a ShellModel,
    kind: MassMatrix,
    fact: Factorizer,
    hval: Vec<f64>,
    diag: Vec<f64>,
    force_scale: f64,
    moment_arm: f64,
    /// shift `μ` that made the Hessian positive definite (0 if none needed; relative to the
    /// diagonal for [`MassMatrix::Hessian`], absolute for the uniform shift)
    pub shift: f64,
    /// whether the start Hessian was positive definite unshifted
    pub start_stable: bool,
}

impl<'a> ShellLandscape<'a> {
    /// The landscape of `model` with the mass built at the state `x0`; residual scaled as
    /// Newton's with `opts`' force scale and moment arm.
    pub fn new(
        model: &'a ShellModel,
        x0: &[f64],
        kind: MassMatrix,
        opts: &NewtonOptions,
    ) -> Result<Self, String> {
        let n = model.ndof();
        let mut g = vec![0.0; n];
        let mut hval = vec![0.0; model.pattern.row_idx.len()];
        let (_, mean) = model.assemble(x0, &mut g, &mut hval);
        let mut fact = Factorizer::new(model)?;
        let start_stable = fact.factorize(model, &hval);
        let mut shift = 0.0;
        if !start_stable && kind != MassMatrix::Diagonal {
            let uniform = kind == MassMatrix::HessianUniformShift;
            let d0: Vec<f64> = (0..n).map(|d| hval[model.pattern.diag(d)]).collect();
            let mut mu = if uniform { 1e-8 * mean } else { 1e-4 };
            let mut ok = false;
            for _ in 0..if uniform { 30 } else { 12 } {
                for d in 0..n {
                    if !model.fixed[d] {
                        let a = d0[d].abs();
                        let scale = if uniform {
                            1.0
                        } else if a > 0.0 {
                            a
                        } else {
                            mean
                        };
                        hval[model.pattern.diag(d)] = d0[d] + mu * scale;
                    }
                }
                if fact.factorize(model, &hval) {
                    ok = true;
                    break;
                }
                mu *= 10.0;
            }
            if !ok {
                return Err(format!(
                    "dynamic relaxation: no positive definite mass up to a shift {mu:.1e}"
                ));
            }
            shift = mu;
        }
        let diag = (0..n)
            .map(|d| {
                let h = hval[model.pattern.diag(d)].abs();
                if h > 0.0 {
                    h
                } else {
                    mean
                }
            })
            .collect();
        Ok(ShellLandscape {
            model,
            kind,
            fact,
            hval,
            diag,
            force_scale: opts.force_scale,
            moment_arm: opts.moment_arm,
            shift,
            start_stable,
        })
    }
}

impl Landscape for ShellLandscape<'_> {
    fn energy_gradient(&mut self, x: &[f64], g: &mut [f64]) -> f64 {
        let e = energy_gradient(self.model, x, g);
        for (d, gd) in g.iter_mut().enumerate() {
            if self.model.fixed[d] {
                *gd = 0.0;
            }
        }
        e
    }
    fn inverse_mass(&mut self, f: &[f64], a: &mut [f64]) {
        match self.kind {
            MassMatrix::Hessian | MassMatrix::HessianUniformShift => {
                a.copy_from_slice(f);
                for (d, ad) in a.iter_mut().enumerate() {
                    if self.model.fixed[d] {
                        *ad = 0.0;
                    }
                }
                self.fact.solve(a);
            }
            MassMatrix::Diagonal => {
                for d in 0..f.len() {
                    a[d] = if self.model.fixed[d] {
                        0.0
                    } else {
                        f[d] / self.diag[d]
                    };
                }
            }
        }
        for (d, ad) in a.iter_mut().enumerate() {
            if self.model.fixed[d] {
                *ad = 0.0;
            }
        }
    }
    fn mass_product(&mut self, v: &[f64], out: &mut [f64]) {
        match self.kind {
            MassMatrix::Hessian | MassMatrix::HessianUniformShift => {
                symmetric_product(self.model, &self.hval, v, out)
            }
            MassMatrix::Diagonal => {
                for d in 0..v.len() {
                    out[d] = self.diag[d] * v[d];
                }
            }
        }
        for (d, o) in out.iter_mut().enumerate() {
            if self.model.fixed[d] {
                *o = 0.0;
            }
        }
    }
    /// The largest nodal displacement, edge-angle changes counted times the moment arm.
    fn move_size(&self, dx: &[f64]) -> f64 {
        let mut r: f64 = 0.0;
        for (d, v) in dx.iter().enumerate() {
            if !self.model.fixed[d] {
                let w = if self.model.is_angle(d) {
                    v.abs() * self.moment_arm
                } else {
                    v.abs()
                };
                r = r.max(w);
            }
        }
        r
    }
    fn residual(&self, f: &[f64]) -> f64 {
        let mut r: f64 = 0.0;
        for (d, v) in f.iter().enumerate() {
            if self.model.fixed[d] {
                continue;
            }
            let w = if self.model.is_angle(d) {
                v.abs() / self.moment_arm
            } else {
                v.abs()
            };
            r = r.max(w);
        }
        r / self.force_scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamic_relaxation::{relax, Damping, FireParameters, RelaxOptions, RelaxStatus};
    use crate::mesh::{Mesh, Sizing};
    use crate::shell::Material;
    use crate::solver::Newton;

    /// A clamped, pressurized and point-loaded cap of the unit sphere relaxed from its
    /// stress-free state reaches the equilibrium Newton finds (an independent method on the
    /// same energy: line-searched Newton with exact Hessians), with both damping rules, and
    /// the relaxed energy is Newton's.
    #[test]
    fn small_cap_reaches_the_newton_equilibrium() {
        let mesh = Mesh::cap(1.0, 0.3, &Sizing::uniform(0.04), 0);
        let mat = Material {
            young: 1.0,
            poisson: 0.3,
            thickness: 1e-2,
        };
        let mut model = ShellModel::new(mesh, mat, 2e-5);
        let last = model.mesh.rings.len() - 1;
        model.clamp_ring(last);
        let pole = model.mesh.rings[0][0];
        model.point_loads.push((pole, [0.0, 0.0, -5e-7]));
        let opts = NewtonOptions::new(2e-5, 1e-10, 0.04);
        let mut xn = model.x_ref.clone();
        let st = Newton::new(&model)
            .expect("symbolic analysis")
            .solve(&model, &mut xn, &opts);
        assert!(st.at_stable_equilibrium(), "{st:?}");
        let moved = xn
            .iter()
            .zip(&model.x_ref)
            .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()));
        for (kind, damping, dt) in [
            (MassMatrix::Hessian, Damping::Viscous { ratio: 0.7 }, 0.5),
            (
                MassMatrix::Hessian,
                Damping::Fire(FireParameters::default()),
                0.2,
            ),
        ] {
            let x0 = model.x_ref.clone();
            let mut land = ShellLandscape::new(&model, &x0, kind, &opts).expect("mass");
            let ro = RelaxOptions {
                damping,
                dt,
                dt_max: 1.0,
                max_steps: 5000,
                rtol: 1e-10,
                max_move: f64::INFINITY,
            };
            let mut x = x0.clone();
            let rs = relax(&mut land, &mut x, &ro, |_, _, _, _| {});
            assert_eq!(rs.status, RelaxStatus::Converged, "{damping:?}: {rs:?}");
            let err = x
                .iter()
                .zip(&xn)
                .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()));
            // both stop at residual 1e-10 of the force scale; the state differs by ≈ that
            // over the stiffness, far below the displacement
            assert!(err < 1e-6 * moved, "{damping:?}: {err} of {moved} ({rs:?})");
            let en = model.energy(&xn).0;
            assert!(
                (rs.energy - en).abs() < 1e-9 * en.abs(),
                "{} {en}",
                rs.energy
            );
        }
    }
}
