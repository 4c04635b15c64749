//! A solved wrinkled shell: the state in each region, the mean shape, the profiles across
//! the three regions and the hoop stress of the tensile regions.

use super::annulus::Annulus;
use super::{outer_rhs, TensionFieldProblem};
use crate::model::{ModelSolution, Profiles};
use crate::point_load_core as core;
use shellindent_bvp::multipoint::Multipoint;
use shellindent_bvp::{Solution, Stats};
use std::f64::consts::PI;

/// A solved wrinkled shell.
#[derive(Debug, Clone)]
pub struct TensionFieldSolution {
    pub delta: f64,
    pub force: f64,
    /// `C`: Ψ in the annulus (σ_rr = C/ρ there).
    pub c: f64,
    pub l_inner: f64,
    pub l_outer: f64,
    pub rho_inf: f64,
    /// Poisson's ratio ν of the model (it enters the radial displacement only).
    pub nu: f64,
    /// The stacked collocation solution (inner core in t, outer region in ρ, on s ∈ [0, 1]).
    pub bvp: Solution,
}

impl TensionFieldSolution {
    fn problem(&self) -> TensionFieldProblem {
        TensionFieldProblem {
            delta: self.delta,
            rho_inf: self.rho_inf,
        }
    }
    fn annulus(&self) -> Annulus {
        Annulus {
            force: self.force,
            c: self.c,
        }
    }
    /// `Z(L_I)`.
    pub fn z_inner_edge(&self) -> f64 {
        self.bvp.y[self.bvp.y.len() - 6]
    }

    /// `(Z, Z', Ψ, σ_rr, σ_θθ)` at ρ > 0 in any region (beyond ρ_∞ the exact far field).
    pub fn state(&self, rho: f64) -> [f64; 5] {
        let pb = self.problem();
        let mp = Multipoint::new(&pb);
        if rho <= self.l_inner {
            let t = rho.powf(2.0 / 3.0);
            crate::membrane::core_state(t, &mp.eval(&self.bvp, 0, t), self.force)
        } else if rho <= self.l_outer {
            let a = self.annulus();
            [
                self.mean_shape(rho),
                a.slope(rho),
                self.c,
                self.c / rho,
                0.0,
            ]
        } else if rho <= self.rho_inf {
            let y = mp.eval(&self.bvp, 1, rho);
            let mut f = [0.0; 3];
            outer_rhs(rho, &y, self.force, &mut f);
            [y[0], f[0], y[1], y[1] / rho, y[2]]
        } else {
            let psi = 0.5 * rho - self.force / (2.0 * PI * rho);
            [
                0.0,
                0.0,
                psi,
                psi / rho,
                0.5 + self.force / (2.0 * PI * rho * rho),
            ]
        }
    }

    /// The mean shape Z at any ρ ≥ 0.
    pub fn mean_shape(&self, rho: f64) -> f64 {
        let pb = self.problem();
        let mp = Multipoint::new(&pb);
        if rho <= self.l_inner {
            mp.eval(&self.bvp, 0, rho.powf(2.0 / 3.0))[0]
        } else if rho <= self.l_outer {
            let a = self.annulus();
            self.z_inner_edge() + a.rise(rho) - a.rise(self.l_inner)
        } else if rho <= self.rho_inf {
            mp.eval(&self.bvp, 1, rho)[0]
        } else {
            0.0
        }
    }

    /// Profiles across the three regions: the core and outer meshes, and `annulus_points`
    /// geometrically spaced points in the annulus, with the radial displacement for Poisson's
    /// ratio ν. The radial displacement in the annulus is integrated from
    /// `U_r' = C/ρ − Z'²/2 − Z` by the closed-form primitives.
    pub fn profiles_with(&self, nu: f64, annulus_points: usize) -> Profiles {
        let pb = self.problem();
        let mp = Multipoint::new(&pb);
        let mut p = Profiles::default();
        let (tx, ty) = mp.region(&self.bvp, 0);
        for (&t, y) in tx.iter().zip(&ty).skip(1) {
            p.push_core(t, y, self.force, nu);
        }
        let a = self.annulus();
        let (li, lo) = (self.l_inner, self.l_outer);
        let zi = self.z_inner_edge();
        let u_i = -nu * self.c - li * zi;
        let (aa, bb) = a.ab();
        // Primitives: ∫Z'²/2 and ∫Z.
        let half_sq = |r: f64| {
            0.5 * (aa * aa * r + r.powi(3) / 3.0 + bb * bb * r.powi(5) / 5.0 + aa * r * r
                - 2.0 * aa * bb * r.powi(3) / 3.0
                - bb * r.powi(4) / 2.0)
        };
        let int_z = |r: f64| {
            (zi - a.rise(li)) * r + aa * r * r / 2.0 + r.powi(3) / 6.0 - bb * r.powi(4) / 12.0
        };
        for k in 1..annulus_points.max(2) {
            let r = li * (lo / li).powf(k as f64 / annulus_points.max(2) as f64);
            p.push(
                r,
                zi + a.rise(r) - a.rise(li),
                a.slope(r),
                self.c,
                self.c / r,
                0.0,
                u_i + self.c * (r / li).ln() - (half_sq(r) - half_sq(li)) - (int_z(r) - int_z(li)),
            );
        }
        let (rx, ry) = mp.region(&self.bvp, 1);
        for (&r, y) in rx.iter().zip(&ry) {
            let mut f = [0.0; 3];
            outer_rhs(r, y, self.force, &mut f);
            p.push(
                r,
                y[0],
                f[0],
                y[1],
                y[1] / r,
                y[2],
                r * y[2] - nu * y[1] - r * y[0],
            );
        }
        p
    }

    /// The smallest hoop stress in the inner and the outer tensile region, sampled on the
    /// collocation meshes and between their nodes.
    pub fn tensile_hoop_minimum(&self) -> (f64, f64) {
        let pb = self.problem();
        let mp = Multipoint::new(&pb);
        let (mut inner, mut outer) = (f64::INFINITY, f64::INFINITY);
        let (a0, b0) = mp.intervals(&self.bvp.p)[0];
        for (i, w) in self.bvp.x.windows(2).enumerate() {
            for q in 0..4 {
                let s = w[0] + (w[1] - w[0]) * q as f64 / 4.0;
                if i == 0 && q == 0 {
                    continue;
                }
                let y = self.bvp.eval(s);
                let t = a0 + s * (b0 - a0);
                inner = inner.min(core::hoop_times_t(t, &y, self.force) / t);
                // The outer region's Ψ' at the same s.
                outer = outer.min(y[5]);
            }
        }
        (inner, outer)
    }
}

impl ModelSolution for TensionFieldSolution {
    fn depth(&self) -> f64 {
        self.delta
    }
    fn force(&self) -> f64 {
        self.force
    }
    /// The profiles with 200 points in the annulus ([`Self::profiles_with`]).
    fn profiles(&self) -> Profiles {
        self.profiles_with(self.nu, 200)
    }
    /// σ_θθ = 0 in the annulus and is tensile outside it: the minimum is 0, at L_I.
    fn hoop_minimum(&self) -> (f64, f64) {
        (0.0, self.l_inner)
    }
    /// The wrinkled annulus `[L_I, L_O]`.
    fn hoop_zone(&self) -> Option<(f64, f64)> {
        Some((self.l_inner, self.l_outer))
    }
    fn stats(&self) -> &Stats {
        &self.bvp.stats
    }
}
