//! The wrinkle number that minimizes the energy (issue 10, item 4): at a fixed depth δ,
//! equilibria seeded with each azimuthal number `m` of a range and converged on the same
//! mesh; their total energies compared.
//!
//! A seed is the given state made axisymmetric ([`axisymmetrize`]: on every ring the
//! displacement's cylindrical components replaced by their ring averages, which removes the
//! wrinkles the state had) plus a normal displacement
//! `w(s, φ) = A cos(mφ) sin²(π (s − s_I)/(s_O − s_I))` for `s_I < s < s_O` (zero outside),
//! `s` the geodesic distance from the pole and `φ` the azimuth of the reference node, along
//! the reference sphere normal; edge angles untouched. Newton (with shifts and line search,
//! a descent method) then converges it to a nearby equilibrium, which is accepted only at a
//! stable state (positive definite Hessian). The dominant `m` of the result is measured
//! again ([`crate::wrinkles::measure`]): a seed may relax to another number.
//!
//! The energy compared is the total potential at the prescribed pole depth,
//! `E = W_stretch + W_bend − p V` ([`ShellModel::energy`]): with δ held, the indenter does no
//! work between states of the same depth, so the stable state of least `E` is the one the
//! loading would select in the absence of barriers.

use crate::model::ShellModel;
use crate::run::InflatedReference;
use crate::solver::{Newton, NewtonOptions, NewtonStats};
use crate::wrinkles::{measure, Measures};

/// One seeded equilibrium.
#[derive(Clone, Debug)]
pub struct Seeded {
    /// the azimuthal number of the seed
    pub m_seed: usize,
    /// Newton statistics of its solve
    pub stats: NewtonStats,
    /// total potential E = W − pV \[J\]
    pub energy: f64,
    /// the measurements of the converged state (its dominant m, amplitude, zone, energies)
    pub measures: Measures,
    /// the converged state
    pub x: Vec<f64>,
}

/// The state `x` plus the seed pattern of number `m`, amplitude `amplitude` \[m\] on the
/// annulus `zone = (s_I, s_O)` of geodesic distances \[m\] (see the module doc).
pub fn seed(model: &ShellModel, x: &[f64], m: usize, amplitude: f64, zone: (f64, f64)) -> Vec<f64> {
    let mut y = x.to_vec();
    let (s0, s1) = zone;
    let r = model.mesh.radius;
    for (i, p) in model.mesh.nodes.iter().enumerate() {
        let rr = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        let s = r * (p[2] / rr).clamp(-1.0, 1.0).acos();
        if s <= s0 || s >= s1 {
            continue;
        }
        let phi = p[1].atan2(p[0]);
        let bump = (std::f64::consts::PI * (s - s0) / (s1 - s0)).sin().powi(2);
        let w = amplitude * (m as f64 * phi).cos() * bump;
        for c in 0..3 {
            let d = 3 * i + c;
            if !model.fixed[d] {
                y[d] += w * p[c] / rr;
            }
        }
    }
    y
}

/// The state `x` with, on every ring of the mesh, the cylindrical components
/// `(u_r, u_φ, u_z)` of each node's displacement from the reference replaced by their
/// average over the ring: the axisymmetric part of the state. Fixed DOFs and edge angles
/// keep their values.
pub fn axisymmetrize(model: &ShellModel, x: &[f64]) -> Vec<f64> {
    let mut y = x.to_vec();
    let xr = &model.x_ref;
    for ring in &model.mesh.rings {
        if ring.len() < 2 {
            continue;
        }
        let frame = |i: usize| {
            let phi = xr[3 * i + 1].atan2(xr[3 * i]);
            (phi.cos(), phi.sin())
        };
        let mut mean = [0.0; 3];
        for &i in ring {
            let (c, s) = frame(i);
            let u: [f64; 3] = std::array::from_fn(|k| x[3 * i + k] - xr[3 * i + k]);
            mean[0] += c * u[0] + s * u[1];
            mean[1] += -s * u[0] + c * u[1];
            mean[2] += u[2];
        }
        for v in &mut mean {
            *v /= ring.len() as f64;
        }
        for &i in ring {
            let (c, s) = frame(i);
            let u = [
                c * mean[0] - s * mean[1],
                s * mean[0] + c * mean[1],
                mean[2],
            ];
            for k in 0..3 {
                if !model.fixed[3 * i + k] {
                    y[3 * i + k] = xr[3 * i + k] + u[k];
                }
            }
        }
    }
    y
}

/// Seeds `x` with number `m` and converges it (see the module doc); `None` if the solve did
/// not end at a stable equilibrium (its statistics are returned instead).
#[allow(clippy::too_many_arguments)]
pub fn seed_and_solve(
    model: &ShellModel,
    newton: &mut Newton,
    x: &[f64],
    m: usize,
    amplitude: f64,
    zone: (f64, f64),
    opts: &NewtonOptions,
    reference: &InflatedReference,
) -> Result<Seeded, NewtonStats> {
    let mut y = seed(model, &axisymmetrize(model, x), m, amplitude, zone);
    let st = newton.solve(model, &mut y, opts);
    if !st.at_stable_equilibrium() {
        return Err(st);
    }
    let (energy, _) = model.energy(&y);
    let (measures, _) = measure(
        model,
        &y,
        reference.strain,
        reference.lift,
        reference.volume,
    );
    Ok(Seeded {
        m_seed: m,
        stats: st,
        energy,
        measures,
        x: y,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{Mesh, Sizing};
    use crate::shell::Material;
    use crate::spectrum::{dominant_m, ring_spectra};
    use crate::stability::normal_displacement;

    /// A unit sphere's cap of half-angle 0.3 rad, uniform 0.01 mesh, t = 1e-3, E = 1.
    fn unit_cap() -> ShellModel {
        let mesh = Mesh::cap(1.0, 0.3, &Sizing::uniform(0.01), 0);
        let mat = Material {
            young: 1.0,
            poisson: 0.3,
            thickness: 1e-3,
        };
        ShellModel::new(mesh, mat, 0.0)
    }

    /// Making a seeded axisymmetric state axisymmetric removes the seed, and leaves an
    /// axisymmetric displacement (a uniform radial expansion and lift) as it is.
    #[test]
    fn axisymmetrize_removes_the_seed_only() {
        let model = unit_cap();
        let mut x = model.x_ref.clone();
        for i in 0..model.n_nodes() {
            for c in 0..3 {
                x[3 * i + c] *= 1.001;
            }
            x[3 * i + 2] += 1e-3 * model.x_ref[3 * i].hypot(model.x_ref[3 * i + 1]);
        }
        let y = seed(&model, &x, 9, 1e-4, (0.05, 0.2));
        let z = axisymmetrize(&model, &y);
        let err = z
            .iter()
            .zip(&x)
            .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
        // the seed's ring mean vanishes to the round-off of the trapezoid sum over the ring
        assert!(err < 1e-15 * 1e3, "{err}");
        let moved = y
            .iter()
            .zip(&x)
            .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
        assert!(moved > 0.9e-4);
    }

    /// The seed has the requested azimuthal number and amplitude on the rings of the
    /// annulus, and vanishes outside it.
    #[test]
    fn seed_has_its_number_and_support() {
        let model = unit_cap();
        let x = model.x_ref.clone();
        for m in [7usize, 12] {
            let y = seed(&model, &x, m, 1e-4, (0.05, 0.2));
            let w = normal_displacement(&model, &y);
            let spectra = ring_spectra(&model.mesh, &w, 30);
            assert_eq!(dominant_m(&spectra).map(|d| d.0), Some(m));
            let top = w.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            // the bump peaks at s = 0.125 m: the largest nodal value is within a ring of 1e-4
            assert!(top <= 1e-4 * (1.0 + 1e-12) && top > 0.98e-4, "{top}");
            for (i, p) in model.mesh.nodes.iter().enumerate() {
                let s = p[2].clamp(-1.0, 1.0).acos();
                if !(0.05..=0.2).contains(&s) {
                    assert!(w[i].abs() < 1e-15, "node {i} at s = {s}: {}", w[i]);
                }
            }
        }
    }
}
