//! Dynamic relaxation (issue 10, item 4): the equilibrium reached by damped fictitious
//! dynamics `M ẍ = −∇E(x) − c M ẋ` instead of Newton's descent, so that the state can carry
//! kinetic energy over an energy barrier and hop between metastable equilibria (the paper
//! cites under-damped dynamic relaxation hopping between wrinkle numbers of a planar sheet;
//! its own runs used an over-damped relaxation and stayed at one m).
//!
//! Two damping rules on one integrator (semi-implicit Euler: `v ← v + Δt M⁻¹F`, then
//! `x ← x + Δt v`, `F = −∇E` over the free DOFs):
//! * [`Damping::Viscous`]: constant viscous damping `c = 2ζ` in units of the mass-normalized
//!   frequency (with `M` the Hessian at the start, every mode there has frequency 1, so `ζ`
//!   is the fraction of critical damping of all of them). Under-damped (`ζ < 1`) it
//!   overshoots equilibria and can cross barriers lower than its kinetic energy.
//! * [`Damping::Fire`]: FIRE (Bitzek et al., PRL 97, 170201 (2006)) in the form "FIRE 2.0" of
//!   Guénolé et al., Comput. Mater. Sci. 175, 109584 (2020), Algorithm 2: the velocity is
//!   mixed towards the force direction, `v ← (1−α) v + α |v|_M F̂_M`, the time step grows
//!   while the power `P = F·v` stays positive, and on `P ≤ 0` the state is moved back by
//!   `Δt v / 2`, the velocity zeroed, `Δt` shrunk and `α` reset. Norms are those of the
//!   mass: `|v|_M² = vᵀMv`, `F̂_M = M⁻¹F / |M⁻¹F|_M`. Zeroing the velocity whenever the
//!   state goes uphill makes FIRE a fast *local* minimizer: it does not climb barriers along
//!   its path (the unit test shows both behaviours on a tilted double well).
//!
//! The mass `M` is the problem's ([`Landscape::inverse_mass`]); for the shell
//! ([`crate::shell_relaxation`]) it is the Hessian at the start (factorized once, shifted to
//! positive definite if needed) or its diagonal.
//!
//! Termination: converged when the force residual ([`Landscape::residual`]) of the state and
//! that of the momentum `M v` (per unit fictitious time) are both below `rtol`; otherwise
//! after `max_steps` steps, or at a non-finite energy. The report ([`RelaxStats`]) gives the
//! steps, force evaluations, velocity resets, the largest kinetic energy reached and the
//! start and end energies.

/// A potential energy with a mass for the fictitious dynamics.
pub trait Landscape {
    /// Energy at `x`; writes its gradient into `g` with zeros at the fixed DOFs.
    fn energy_gradient(&mut self, x: &[f64], g: &mut [f64]) -> f64;
    /// `a = M⁻¹ f` (zero at the fixed DOFs).
    fn inverse_mass(&mut self, f: &[f64], a: &mut [f64]);
    /// `out = M v`.
    fn mass_product(&mut self, v: &[f64], out: &mut [f64]);
    /// The convergence measure of a force vector (max norm, scaled).
    fn residual(&self, f: &[f64]) -> f64;
    /// The size of a move `dx`, compared with `max_move` (default: max |dx_i|).
    fn move_size(&self, dx: &[f64]) -> f64 {
        dx.iter().fold(0.0f64, |m, w| m.max(w.abs()))
    }
}

/// The damping rule of the fictitious dynamics (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Damping {
    /// viscous damping `c = 2 ratio` (fraction of critical damping of a unit-frequency mode)
    Viscous {
        /// damping ratio ζ
        ratio: f64,
    },
    /// FIRE 2.0 with its standard parameters ([`FireParameters`])
    Fire(FireParameters),
}

/// FIRE's parameters; the defaults are those of Guénolé et al. (2020), Table 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FireParameters {
    /// initial and reset mixing α₀
    pub alpha_start: f64,
    /// α decay factor on a positive-power step
    pub f_alpha: f64,
    /// time-step growth factor
    pub f_inc: f64,
    /// time-step reduction factor
    pub f_dec: f64,
    /// positive-power steps before Δt grows
    pub n_delay: usize,
    /// smallest time step, in units of the initial one
    pub dt_min_factor: f64,
}

impl Default for FireParameters {
    fn default() -> Self {
        FireParameters {
            alpha_start: 0.25,
            f_alpha: 0.99,
            f_inc: 1.1,
            f_dec: 0.5,
            n_delay: 20,
            dt_min_factor: 0.02,
        }
    }
}

/// Options of a relaxation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RelaxOptions {
    /// damping rule
    pub damping: Damping,
    /// (initial) time step, in the fictitious time of `M`
    pub dt: f64,
    /// largest time step (FIRE)
    pub dt_max: f64,
    /// step limit
    pub max_steps: usize,
    /// tolerance on the force and momentum residuals
    pub rtol: f64,
    /// largest move in one step ([`Landscape::move_size`]; ∞ = none): the usual FIRE safeguard
    /// against the first steps from a far-from-equilibrium start; the velocity is scaled
    /// down with the step
    pub max_move: f64,
}

/// How a relaxation ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RelaxStatus {
    /// force and momentum residuals below `rtol`
    Converged,
    /// `max_steps` reached
    MaxSteps,
    /// the energy or state became non-finite
    NonFinite,
}

/// The termination report of a relaxation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RelaxStats {
    /// how it ended
    pub status: RelaxStatus,
    /// time steps taken
    pub steps: usize,
    /// energy-and-gradient evaluations
    pub evaluations: usize,
    /// final force residual
    pub residual: f64,
    /// final momentum residual
    pub momentum_residual: f64,
    /// energy at the start
    pub energy_start: f64,
    /// energy at the end
    pub energy: f64,
    /// largest kinetic energy ½vᵀMv reached
    pub kinetic_max: f64,
    /// FIRE's velocity resets (power ≤ 0)
    pub resets: usize,
    /// steps whose move was capped by `max_move`
    pub limited: usize,
    /// last time step
    pub dt: f64,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Relaxes `x` by damped dynamics from rest (see the module doc). `observe(step, x,
/// energy, residual)` is called after every step (progress, trajectories).
pub fn relax<L: Landscape>(
    land: &mut L,
    x: &mut [f64],
    opt: &RelaxOptions,
    mut observe: impl FnMut(usize, &[f64], f64, f64),
) -> RelaxStats {
    let n = x.len();
    let (mut g, mut f, mut a) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut v, mut mv) = (vec![0.0; n], vec![0.0; n]);
    let mut e = land.energy_gradient(x, &mut g);
    let mut st = RelaxStats {
        status: RelaxStatus::MaxSteps,
        steps: 0,
        evaluations: 1,
        residual: f64::INFINITY,
        momentum_residual: 0.0,
        energy_start: e,
        energy: e,
        kinetic_max: 0.0,
        resets: 0,
        limited: 0,
        dt: opt.dt,
    };
    let forces = |g: &[f64], f: &mut [f64]| {
        for (fi, gi) in f.iter_mut().zip(g) {
            *fi = -gi;
        }
    };
    forces(&g, &mut f);
    land.inverse_mass(&f, &mut a);
    st.residual = land.residual(&f);
    if !e.is_finite() || !st.residual.is_finite() {
        st.status = RelaxStatus::NonFinite;
        return st;
    }
    if st.residual <= opt.rtol {
        st.status = RelaxStatus::Converged;
        return st;
    }
    let (mut dt, mut alpha, mut n_pos) = (opt.dt, 0.0, 0usize);
    if let Damping::Fire(p) = opt.damping {
        alpha = p.alpha_start;
    }
    while st.steps < opt.max_steps {
        st.steps += 1;
        match opt.damping {
            Damping::Viscous { ratio } => {
                let damp = 1.0 / (1.0 + 2.0 * ratio * dt);
                for d in 0..n {
                    v[d] = (v[d] + dt * a[d]) * damp;
                }
            }
            Damping::Fire(p) => {
                let power = dot(&f, &v);
                if power > 0.0 {
                    n_pos += 1;
                    if n_pos > p.n_delay {
                        dt = (dt * p.f_inc).min(opt.dt_max);
                        alpha *= p.f_alpha;
                    }
                } else {
                    n_pos = 0;
                    if st.steps > 1 {
                        st.resets += 1;
                        dt = (dt * p.f_dec).max(p.dt_min_factor * opt.dt);
                        alpha = p.alpha_start;
                        for d in 0..n {
                            x[d] -= 0.5 * dt * v[d];
                        }
                        v.iter_mut().for_each(|w| *w = 0.0);
                    }
                }
                for d in 0..n {
                    v[d] += dt * a[d];
                }
                if power > 0.0 {
                    land.mass_product(&v, &mut mv);
                    let (vn, an) = (dot(&v, &mv).max(0.0).sqrt(), dot(&a, &f).max(0.0).sqrt());
                    if an > 0.0 {
                        for d in 0..n {
                            v[d] = (1.0 - alpha) * v[d] + alpha * vn / an * a[d];
                        }
                    }
                }
            }
        }
        let top = land.move_size(&v) * dt;
        if top > opt.max_move {
            let scale = opt.max_move / top;
            v.iter_mut().for_each(|w| *w *= scale);
            st.limited += 1;
        }
        for d in 0..n {
            x[d] += dt * v[d];
        }
        e = land.energy_gradient(x, &mut g);
        st.evaluations += 1;
        forces(&g, &mut f);
        land.inverse_mass(&f, &mut a);
        land.mass_product(&v, &mut mv);
        st.kinetic_max = st.kinetic_max.max(0.5 * dot(&v, &mv));
        st.residual = land.residual(&f);
        st.momentum_residual = land.residual(&mv);
        st.energy = e;
        st.dt = dt;
        if !e.is_finite() || !st.residual.is_finite() || !x.iter().all(|w| w.is_finite()) {
            st.status = RelaxStatus::NonFinite;
            return st;
        }
        observe(st.steps, x, e, st.residual);
        if st.residual <= opt.rtol && st.momentum_residual <= opt.rtol {
            st.status = RelaxStatus::Converged;
            return st;
        }
    }
    st
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `E = ½xᵀAx − bᵀx + Σ w(x_k)` with an optional tilted double well `w`, unit mass.
    struct Test {
        a: Vec<Vec<f64>>,
        b: Vec<f64>,
        well: Option<f64>,
    }

    impl Landscape for Test {
        fn energy_gradient(&mut self, x: &[f64], g: &mut [f64]) -> f64 {
            let n = x.len();
            let mut e = 0.0;
            for i in 0..n {
                g[i] = -self.b[i];
                e -= self.b[i] * x[i];
                for j in 0..n {
                    g[i] += self.a[i][j] * x[j];
                    e += 0.5 * x[i] * self.a[i][j] * x[j];
                }
                if let Some(tilt) = self.well {
                    e += (x[i] * x[i] - 1.0).powi(2) + tilt * x[i];
                    g[i] += 4.0 * x[i] * (x[i] * x[i] - 1.0) + tilt;
                }
            }
            e
        }
        fn inverse_mass(&mut self, f: &[f64], a: &mut [f64]) {
            a.copy_from_slice(f);
        }
        fn mass_product(&mut self, v: &[f64], out: &mut [f64]) {
            out.copy_from_slice(v);
        }
        fn residual(&self, f: &[f64]) -> f64 {
            f.iter().fold(0.0, |m, v| m.max(v.abs()))
        }
    }

    fn opts(damping: Damping, dt: f64) -> RelaxOptions {
        RelaxOptions {
            damping,
            dt,
            dt_max: 10.0 * dt,
            max_steps: 200_000,
            rtol: 1e-10,
            max_move: f64::INFINITY,
        }
    }

    /// On an ill-conditioned quadratic (eigenvalues 1 and 100) both rules reach the exact
    /// minimizer `A⁻¹b` from rest and report convergence with the minimal energy −½bᵀA⁻¹b.
    #[test]
    fn quadratic_reaches_the_exact_minimizer() {
        // A = Q diag(1, 100) Qᵀ with Q the rotation by 30°
        let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        let a = vec![
            vec![c * c + 100.0 * s * s, 99.0 * c * s],
            vec![99.0 * c * s, s * s + 100.0 * c * c],
        ];
        let b = vec![1.0, -2.0];
        let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        let xs = [
            (a[1][1] * b[0] - a[0][1] * b[1]) / det,
            (a[0][0] * b[1] - a[1][0] * b[0]) / det,
        ];
        let e_min = -0.5 * (b[0] * xs[0] + b[1] * xs[1]);
        for damping in [
            Damping::Viscous { ratio: 0.5 },
            Damping::Fire(FireParameters::default()),
        ] {
            let mut p = Test {
                a: a.clone(),
                b: b.clone(),
                well: None,
            };
            let mut x = vec![0.0, 0.0];
            // stable for semi-implicit Euler: dt < 2/ω_max = 0.2
            let st = relax(&mut p, &mut x, &opts(damping, 0.02), |_, _, _, _| {});
            assert_eq!(st.status, RelaxStatus::Converged, "{damping:?}: {st:?}");
            let err = (x[0] - xs[0]).abs().max((x[1] - xs[1]).abs());
            // |x − x*| ≤ residual / λ_min = 1e-10
            assert!(err < 1.5e-10, "{damping:?}: {err}");
            assert!((st.energy - e_min).abs() < 1e-12, "{damping:?}: {st:?}");
        }
    }

    /// The tilted double well `E = (x² − 1)² + 0.3 x`: minima at the roots of
    /// `4x³ − 4x + 0.3 = 0` (closed form below), the one near −1 the global one. Released
    /// at rest from x = 1.5 (E = 2.01, above the barrier E ≈ 1.02 at x ≈ 0.075), in the
    /// basin of the metastable minimum near +0.96 for any descent: the over-damped dynamics
    /// and FIRE stop there, the under-damped dynamics (ζ = 0.05..0.2) carries its kinetic
    /// energy over the barrier and ends in the global minimum.
    #[test]
    fn under_damped_relaxation_hops_over_a_barrier() {
        // t³ + pt + q = 0 with p = −1, q = 0.075: three real roots by the trigonometric form
        let (p, q) = (-1.0f64, 0.075f64);
        let r = 2.0 * (-p / 3.0).sqrt();
        let phi = ((3.0 * q / (2.0 * p)) * (-3.0 / p).sqrt()).acos() / 3.0;
        let roots: Vec<f64> = (0..3)
            .map(|k| r * (phi - 2.0 * std::f64::consts::PI * k as f64 / 3.0).cos())
            .collect();
        let right = roots.iter().cloned().fold(f64::MIN, f64::max);
        let left = roots.iter().cloned().fold(f64::MAX, f64::min);
        let energy = |x: f64| (x * x - 1.0f64).powi(2) + 0.3 * x;
        assert!(energy(left) < energy(right));
        let run = |damping: Damping| {
            let mut prob = Test {
                a: vec![vec![0.0]],
                b: vec![0.0],
                well: Some(0.3),
            };
            let mut x = vec![1.5];
            let st = relax(&mut prob, &mut x, &opts(damping, 0.01), |_, _, _, _| {});
            assert_eq!(st.status, RelaxStatus::Converged, "{damping:?}: {st:?}");
            (x[0], st)
        };
        for ratio in [0.05, 0.1] {
            let (x, st) = run(Damping::Viscous { ratio });
            assert!((x - left).abs() < 1e-9, "ζ = {ratio}: {x} vs {left}");
            assert!((st.energy - energy(left)).abs() < 1e-12);
            assert!(st.kinetic_max > energy(1.5) - 1.1, "{st:?}");
        }
        let (x, _) = run(Damping::Viscous { ratio: 2.0 });
        assert!((x - right).abs() < 1e-9, "over-damped: {x} vs {right}");
        let (x, st) = run(Damping::Fire(FireParameters::default()));
        assert!((x - right).abs() < 1e-9, "FIRE: {x} vs {right}");
        assert!(st.resets >= 1);
    }
}
