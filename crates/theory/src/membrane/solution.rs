//! A solved axisymmetric membrane shell: the state anywhere from the collocation solution,
//! the profiles, the compressive annulus and the minimum of the hoop stress (the membrane
//! model's equations: [`super`]).

use super::{core, Profiles};
use crate::model::ModelSolution;
use crate::roots::golden_minimum;
use shellindent_bvp::{Solution, Stats};

/// A solved axisymmetric membrane shell.
#[derive(Debug, Clone)]
pub struct MembraneSolution {
    /// Depth Δ and force F.
    pub delta: f64,
    pub force: f64,
    /// Poisson's ratio ν of the model (it enters the radial displacement only).
    pub nu: f64,
    pub rho_inf: f64,
    /// The collocation solution in `t = ρ^{2/3}`.
    pub bvp: Solution,
}

/// `(Z, Z', Ψ, σ_rr, σ_θθ)` at `t > 0` of the point-load core from its unknowns.
pub(crate) fn core_state(t: f64, y: &[f64], force: f64) -> [f64; 5] {
    let mut f = [0.0; 3];
    core::rhs(t, y, force, &mut f);
    let [z, w, _] = core::physical(t, y, force);
    [
        z,
        f[0] / (1.5 * t.sqrt()),
        t.sqrt() * w,
        w / t,
        core::hoop_times_t(t, y, force) / t,
    ]
}

impl Profiles {
    /// Append a point of the point-load core at `t > 0`, `U_r = ρσ_θθ − νΨ − ρZ`.
    pub(crate) fn push_core(&mut self, t: f64, y: &[f64], force: f64, nu: f64) {
        let [z, slope, psi, srr, stt] = core_state(t, y, force);
        let rho = t.powf(1.5);
        self.push(rho, z, slope, psi, srr, stt, rho * stt - nu * psi - rho * z);
    }
}

impl MembraneSolution {
    /// `(Z, Z', Ψ, σ_rr, σ_θθ)` at ρ > 0 from the interpolant.
    pub fn state(&self, rho: f64) -> [f64; 5] {
        let t = rho.powf(2.0 / 3.0);
        let y = self.bvp.eval(t);
        core_state(t, &y, self.force)
    }

    /// Hoop stress σ_θθ at ρ > 0.
    pub fn hoop(&self, rho: f64) -> f64 {
        self.state(rho)[4]
    }

    /// The profiles on the mesh (the node at ρ = 0 left out: Z', σ_rr and σ_θθ are singular
    /// under a point force), with the radial displacement for Poisson's ratio ν.
    pub fn profiles_for(&self, nu: f64) -> Profiles {
        let mut p = Profiles::default();
        for (i, &t) in self.bvp.x.iter().enumerate().skip(1) {
            p.push_core(t, &self.bvp.y[3 * i..3 * i + 3], self.force, nu);
        }
        p
    }

    /// The annulus `[ρ₁, ρ₂]` where σ_θθ < 0, or `None` below the onset.
    pub fn compressive_zone(&self) -> Option<(f64, f64)> {
        crate::onset::compressive_zone(|r| self.hoop(r), self.hoop_minimum(), self.rho_inf)
    }

    /// The minimum of the hoop stress over ρ > 0 and where it is: located on the mesh, then
    /// refined by golden-section search on the interpolant.
    pub fn hoop_minimum(&self) -> (f64, f64) {
        let x = &self.bvp.x;
        let n = 3;
        let mut best = (f64::INFINITY, 1);
        for (i, &xi) in x.iter().enumerate().skip(1) {
            let y = &self.bvp.y[n * i..n * i + n];
            let s = core::hoop_times_t(xi, y, self.force) / xi;
            if s < best.0 {
                best = (s, i);
            }
        }
        let i = best.1;
        let lo = x[i - 1].max(x[1] * 1e-3);
        let hi = x[(i + 1).min(x.len() - 1)];
        let h = |t: f64| core::hoop_times_t(t, &self.bvp.eval(t), self.force) / t;
        let (tmin, smin) = golden_minimum(h, lo, hi);
        (smin, tmin.powf(1.5))
    }
}

impl ModelSolution for MembraneSolution {
    fn depth(&self) -> f64 {
        self.delta
    }
    fn force(&self) -> f64 {
        self.force
    }
    fn profiles(&self) -> Profiles {
        self.profiles_for(self.nu)
    }
    fn hoop_minimum(&self) -> (f64, f64) {
        MembraneSolution::hoop_minimum(self)
    }
    fn hoop_zone(&self) -> Option<(f64, f64)> {
        self.compressive_zone()
    }
    fn stats(&self) -> &Stats {
        &self.bvp.stats
    }
}
