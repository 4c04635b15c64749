//! The axisymmetric membrane shell (τ = ∞): SI eqs. (6) [fvk1:mem] and (7) [fvk2:mem], with the
//! hoop stress free to turn compressive (the "perfectly axisymmetric" shell of Vella et al.
//! 2011, the dotted and dash-dotted curves of the paper's figs. 2 and 3).
//!
//! # The equations and their regular form
//!
//! Vertical force balance (fvk1:mem) integrates once over a disc of radius ρ, the point force
//! giving the constant:
//!
//! ```text
//!   ρΨ − Ψ Z' = ρ²/2 − F/(2π)   ⇒   Z' = ρ + (F/π − ρ²)/(2Ψ).                 (1)
//! ```
//!
//! Compatibility (fvk2:mem) is `ρ[(ρΨ)'/ρ]' = ρZ' − Z'²/2`. With the SI's `Φ = ρΨ`,
//! `η = ρ²` (its eq. (39) [outerPhieqn]), (1) and (7) [fvk2:mem] become
//!
//! ```text
//!   dZ/dη = 1/2 + (F/π − η)/(4Φ),     d²Φ/dη² = (1/8)[1 − ((F/π − η)/(2Φ))²].     (2)
//! ```
//!
//! Near the point force, stretching balances the force as in Föppl's flat membrane (SI
//! section "The inner tensile region"): `Φ ≈ a η^{2/3}`, that is `Ψ ≈ a ρ^{1/3}` and
//! `σ_rr = Ψ/ρ ≈ a ρ^{-2/3}`, with `a³ = 9F²/(64π²)` from the second of (2). The solution is
//! smooth in `t = η^{1/3} = ρ^{2/3}` once the leading powers are divided out: with
//! `Φ = t² W` and `U = t dΦ/dη`, (2) reads
//!
//! ```text
//!   Z_t = 3t²/2 + 3(F/π − t³)/(4W),
//!   W_t = (3U − 2W)/t,
//!   U_t = [U − 3(F/π − t³)²/(32 W²)]/t + 3t³/8,                                  (3)
//! ```
//!
//! and `W`, `U` are power series in `t` (the linearization about the core has the exponents
//! `t²` and `t⁻³`; the second is excluded by regularity). At `t = 0` regularity requires
//! `U(0) = 3F²/(32π² W(0)²)` (so `W(0) = a`, `U(0) = 2a/3`) and gives `W_t(0) = U_t(0) = 0`,
//! `Z_t(0) = 3F/(4πW(0))`. The unknowns actually integrated are `(Z, ω, σ)` of
//! [`crate::point_load_core`], free of the cancellation that `3U − 2W` and `U − N` suffer
//! near the indenter, with a regular singular term. The radial
//! displacement `u_r = ρΨ' − νΨ − ρZ ∝ ρ^{1/3}` then vanishes at the indenter by itself:
//! the condition `lim (ρΨ' − νΨ) = 0` of the SI holds for every regular solution, so ν does
//! not enter the membrane problem.
//!
//! Back in the physical variables: `ρ = t^{3/2}`, `Ψ = t^{1/2} W`, `σ_rr = Ψ/ρ = W/t`,
//! `σ_θθ = Ψ' = (2U − W)/t`, `Z' = Z_t/(3t^{1/2}/2)` and
//! `U_r = ρσ_θθ − νΨ − ρZ = t^{1/2}[2U − W − νW − tZ]` (SI eq. (59) [Utensile]).
//!
//! # The far field
//!
//! `Z = 0`, `Ψ₀ = ρ/2 − F/(2πρ)` is an exact solution of (1) and (fvk2:mem) (the SI's
//! eq. (42) [chiOuter]). About it, with `ψ̃ = Ψ − Ψ₀`, (7) [fvk2:mem] integrates exactly to
//! `ψ̃' + ψ̃/ρ − Z = ∫_ρ^∞ Z'²/(2ρ) dρ`, exponentially small, and (1) linearizes to
//! `Z' = q ψ̃`, `q = 2ρ²/(ρ² − F/π)`, so that `ψ̃'' + ψ̃'/ρ − ψ̃/ρ² = q ψ̃`, whose decaying
//! solution has `ψ̃'/ψ̃ = −√q − 1/(2ρ) + O(ρ⁻²)` (WKB). At the truncation radius ρ_∞ we
//! impose
//!
//! ```text
//!   Z = ψ̃' + ψ̃/ρ,     ψ̃' = −(√q + 1/(2ρ)) ψ̃,                                     (4)
//! ```
//!
//! which hold up to terms of relative size ρ⁻² times a quantity that has decayed like
//! `e^{−√2 ρ}`: the result does not depend on ρ_∞ (a test doubles it).

use crate::model::{check_depth, check_poisson, solver_options, Model};
pub use crate::model::{Control, Profiles};
use crate::onset::{hoop_stress_onset, Bracket, Onset};
use crate::point_load_core as core;
use crate::TheoryError;
use shellindent_bvp::{solve, BvpProblem, Guess};
use std::f64::consts::PI;

mod guesses;
mod solution;
pub(crate) use solution::core_state;
pub use solution::MembraneSolution;

/// The discretization: the sixth-order method, twice as fast on the 200-depth sweep as the
/// fourth-order one (0.30 → 0.15 s CPU at tol 1e-6, 1.41 → 0.39 s at 1e-8) with F at least as
/// close to the references (B) (≤ 1.4e-10 at tol 1e-6); its interpolant puts the ends of the
/// compressive annulus at 3.7e-9 of the reference at Δ = 4 (1.5e-9 with the fourth-order
/// method): tests/axisymmetric_membrane.rs.
const METHOD: shellindent_bvp::Method = shellindent_bvp::Method::Mirk6;

/// The mesh growth allowed to a continuation attempt that has a fallback
/// ([`MembraneShell::solve_attempt`]).
const ATTEMPT_NODES: usize = 10;

/// The collocation problem (3)–(4) in `t = ρ^{2/3}` on `[0, t_∞]`; `y = (Z, ω, σ)` of
/// [`crate::point_load_core`], the one
/// unknown parameter is F (under [`Control::Depth`]) or Δ (under [`Control::Force`]).
pub struct MembraneProblem {
    pub control: Control,
    /// Truncation radius ρ_∞.
    pub rho_inf: f64,
}

impl MembraneProblem {
    fn force_depth(&self, p: &[f64]) -> (f64, f64) {
        match self.control {
            Control::Depth(d) => (p[0], d),
            Control::Force(f) => (f, p[0]),
        }
    }
    /// `t_∞ = ρ_∞^{2/3}`.
    pub fn t_inf(&self) -> f64 {
        self.rho_inf.powf(2.0 / 3.0)
    }
}

/// The far-field conditions (4) at ρ from `Ψ`, `Ψ'` and `Z` there.
pub(crate) fn far_field(rho: f64, z: f64, psi: f64, dpsi: f64, force: f64) -> [f64; 2] {
    let psi0 = 0.5 * rho - force / (2.0 * PI * rho);
    let dpsi0 = 0.5 + force / (2.0 * PI * rho * rho);
    let pt = psi - psi0;
    let dpt = dpsi - dpsi0;
    let q = 2.0 * rho * rho / (rho * rho - force / PI);
    let kappa = q.abs().sqrt() + 0.5 / rho;
    [z - (dpt + pt / rho), dpt + kappa * pt]
}

impl BvpProblem for MembraneProblem {
    fn dimension(&self) -> usize {
        3
    }
    fn parameters(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, y: &[f64], p: &[f64], f: &mut [f64]) {
        let (force, _) = self.force_depth(p);
        core::rhs(t, y, force, f);
    }
    fn rhs_jacobian(&self, t: f64, y: &[f64], p: &[f64], dy: &mut [f64], dp: &mut [f64]) -> bool {
        let (force, _) = self.force_depth(p);
        let mut df = [0.0; 3];
        core::jacobian(t, y, force, dy, &mut df);
        match self.control {
            Control::Depth(_) => dp.copy_from_slice(&df),
            Control::Force(_) => dp.iter_mut().for_each(|v| *v = 0.0),
        }
        true
    }
    fn singular_term(&self) -> Option<Vec<f64>> {
        Some(core::SINGULAR_TERM.to_vec())
    }
    fn bc(&self, ya: &[f64], yb: &[f64], p: &[f64], g: &mut [f64]) {
        let (force, depth) = self.force_depth(p);
        g[0] = ya[0] + depth;
        g[1] = ya[2];
        let t = self.t_inf();
        let rho = self.rho_inf;
        let [_, w, _] = core::physical(t, yb, force);
        let psi = t.sqrt() * w;
        let dpsi = core::hoop_times_t(t, yb, force) / t;
        let ff = far_field(rho, yb[0], psi, dpsi, force);
        g[2] = ff[0];
        g[3] = ff[1];
    }
}

/// The axisymmetric membrane model.
#[derive(Debug, Clone, Copy)]
pub struct MembraneShell {
    /// Relative tolerance of the collocation solver.
    pub tol: f64,
    /// Poisson's ratio ν (enters the radial displacement only; default 0.3).
    pub nu: f64,
    /// Override of the truncation radius ρ_∞ (default: `2√Δ + 24`, where the deflection has
    /// decayed by `e^{-34}`).
    pub rho_inf: Option<f64>,
}

impl Default for MembraneShell {
    fn default() -> Self {
        MembraneShell {
            tol: 1e-6,
            nu: 0.3,
            rho_inf: None,
        }
    }
}

impl MembraneShell {
    /// The truncation radius ρ_∞ at depth Δ.
    fn truncation(&self, delta: f64) -> f64 {
        self.rho_inf.unwrap_or(2.0 * delta.sqrt() + 24.0)
    }

    /// Solve the collocation problem under `control` from `guess`.
    fn solve_with(
        &self,
        control: Control,
        rho_inf: f64,
        guess: Guess,
    ) -> Result<MembraneSolution, TheoryError> {
        self.solve_capped(control, rho_inf, guess, None)
    }

    /// [`Self::solve_with`] for a predictor that has a fallback: the mesh may grow to
    /// [`ATTEMPT_NODES`] times the guess's (at least 5 000 nodes) instead of the solver's
    /// 100 000. A converged continuation step grows its mesh by less than 2× (measured on the
    /// sweeps to Δ = 10⁴); a failing one refines by unconverged iterates and used to reach
    /// 40 000–60 000 nodes, 10–100× the cost of a success, before giving up.
    fn solve_attempt(
        &self,
        control: Control,
        rho_inf: f64,
        guess: Guess,
    ) -> Result<MembraneSolution, TheoryError> {
        let cap = (ATTEMPT_NODES * guess.x.len()).max(5000);
        self.solve_capped(control, rho_inf, guess, Some(cap))
    }

    fn solve_capped(
        &self,
        control: Control,
        rho_inf: f64,
        guess: Guess,
        max_nodes: Option<usize>,
    ) -> Result<MembraneSolution, TheoryError> {
        let problem = MembraneProblem { control, rho_inf };
        let mut options = solver_options(self.tol, METHOD);
        if let Some(m) = max_nodes {
            options.max_nodes = m.min(options.max_nodes);
        }
        let sol = solve(&problem, guess, &options)?;
        let (force, delta) = problem.force_depth(&sol.p);
        if !sol.converged() {
            let at = match control {
                Control::Depth(d) => format!("the membrane shell at Δ = {d}"),
                Control::Force(f) => format!("the membrane shell at F = {f}"),
            };
            return Err(TheoryError::not_converged(at, &sol));
        }
        Ok(MembraneSolution {
            delta,
            force,
            nu: self.nu,
            rho_inf,
            bvp: sol,
        })
    }

    /// Δ_c, ρ_c and F_c, with Δ found to `xtol` (default use: 1e-9) by Brent's method on
    /// `[2.2, 2.9]` (the paper's 2.52 lies inside).
    pub fn onset(&self, xtol: f64) -> Result<Onset<MembraneSolution>, TheoryError> {
        hoop_stress_onset(
            self,
            Bracket::Known {
                start: 2.0,
                a: 2.2,
                b: 2.9,
            },
            xtol,
        )
    }
}

impl Model for MembraneShell {
    type Solution = MembraneSolution;

    fn name(&self) -> String {
        "the membrane shell (τ = ∞)".into()
    }

    fn tol(&self) -> f64 {
        self.tol
    }

    /// Solve at depth Δ or force F, from a previous solution if one is given
    /// (continuation), else by continuation in Δ from a small depth. At a prescribed force
    /// the far field is placed for a depth estimate: from the previous solution's F/Δ, or
    /// `F/2` (mirror buckling bounds F/Δ below π, and F/Δ ≥ 1.99).
    fn solve(
        &self,
        control: Control,
        previous: Option<&MembraneSolution>,
    ) -> Result<MembraneSolution, TheoryError> {
        control.check()?;
        check_poisson(self.nu)?;
        if let Control::Depth(d) = control {
            check_depth(d, crate::model::MEMBRANE_MAX_DEPTH, "(0, 1e4]")?;
        }
        let max = crate::model::MEMBRANE_MAX_DEPTH;
        if let Control::Force(force) = control {
            // F/Δ rises towards π and stays below it (mirror buckling, Δ = F/π + √(2F/π) + O(1)
            // at large depth; bench/REFERENCE.md B'): a force above π·Δ_max lies deeper.
            if force > PI * max {
                return Err(TheoryError::OutOfRange {
                    name: "the indentation force F",
                    value: force,
                    range: "(0, π·1e4): F/Δ < π, so a larger force lies beyond Δ = 1e4",
                });
            }
        }
        let delta_est = match control {
            Control::Depth(d) => d,
            Control::Force(force) => previous
                .map(|p| p.delta * force / p.force)
                .unwrap_or(force / 2.0),
        };
        let solution = self.solve_control(control, delta_est, previous)?;
        if solution.delta > max {
            return Err(TheoryError::OutOfRange {
                name: "the indentation depth Δ this force reaches",
                value: solution.delta,
                range: "(0, 1e4]",
            });
        }
        Ok(solution)
    }

    /// Continuation from `prev` with the secant predictor through `prev` and `older`
    /// ([`MembraneShell::secant_guess`]); if that fails, [`Model::solve`] from `prev`.
    fn solve_depth_after(
        &self,
        delta: f64,
        prev: &MembraneSolution,
        older: Option<&MembraneSolution>,
    ) -> Result<MembraneSolution, TheoryError> {
        let control = Control::Depth(delta);
        control.check()?;
        check_depth(delta, crate::model::MEMBRANE_MAX_DEPTH, "(0, 1e4]")?;
        check_poisson(self.nu)?;
        self.march_depth(prev, older, delta)
            .or_else(|_| self.solve(control, Some(prev)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Force control keeps to the depth range: F/Δ < π (mirror buckling), so a force above
    /// π·10⁴ is refused before any solve.
    #[test]
    fn force_beyond_the_depth_range_is_refused() {
        let m = MembraneShell::default();
        match m.solve_force(3.2e4, None) {
            Err(TheoryError::OutOfRange { value, .. }) => assert_eq!(value, 3.2e4),
            other => panic!("expected a range error, got {:?}", other.map(|s| s.delta)),
        }
    }

    #[test]
    fn compressive_zone_brackets_the_minimum_and_grows() {
        let m = MembraneShell::default();
        let below = m.solve_depth(2.0, None).expect("converges");
        assert!(below.compressive_zone().is_none());
        let at4 = m.solve_depth(4.0, Some(&below)).expect("converges");
        let at10 = m.solve_depth(10.0, Some(&at4)).expect("converges");
        let (a1, a2) = at4.compressive_zone().expect("compressive at Δ = 4");
        let (b1, b2) = at10.compressive_zone().expect("compressive at Δ = 10");
        let (_, rmin) = at4.hoop_minimum();
        assert!(a1 < rmin && rmin < a2);
        assert!(at4.hoop(a1).abs() < 1e-9 && at4.hoop(a2).abs() < 1e-9);
        // The axisymmetric annulus widens on both sides as Δ grows (fig. 2, dotted).
        assert!(b2 - b1 > a2 - a1 && b2 > a2);
    }

    /// Near the indenter the stress follows Föppl's point-loaded membrane,
    /// σ_rr ≈ a ρ^{-2/3} with a³ = 9F²/(64π²), and σ_θθ/σ_rr → 1/3.
    #[test]
    fn core_follows_foppl() {
        let s = MembraneShell::default()
            .solve_depth(2.0, None)
            .expect("converges");
        let a = (9.0 * s.force * s.force / (64.0 * PI * PI)).cbrt();
        let rho = 1e-4;
        let st = s.state(rho);
        assert!((st[3] * rho.powf(2.0 / 3.0) / a - 1.0).abs() < 1e-3);
        assert!((st[4] / st[3] - 1.0 / 3.0).abs() < 1e-3);
    }

    /// The truncation radius does not matter: doubling it changes F by < 1e-6.
    #[test]
    fn doubling_the_truncation_radius_changes_nothing() {
        for delta in [1.0, 4.0, 20.0] {
            let base = MembraneShell::default()
                .solve_depth(delta, None)
                .expect("converges");
            let far = MembraneShell {
                rho_inf: Some(2.0 * base.rho_inf),
                ..Default::default()
            }
            .solve_depth(delta, Some(&base))
            .expect("converges");
            let rel = (far.force / base.force - 1.0).abs();
            assert!(
                rel < 1e-6,
                "Δ = {delta}: F = {} vs {} (rel {rel:e})",
                base.force,
                far.force
            );
        }
    }

    /// The profiles on the mesh are the state evaluated there.
    #[test]
    fn profiles_are_the_state_at_the_nodes() {
        let s = MembraneShell::default()
            .solve_depth(4.0, None)
            .expect("converges");
        let p = s.profiles_for(0.3);
        for k in (0..p.rho.len()).step_by(7) {
            let st = s.state(p.rho[k]);
            assert!((p.psi[k] - st[2]).abs() < 1e-9 * (1.0 + st[2].abs()));
            assert!((p.sigma_tt[k] - st[4]).abs() < 1e-9 * (1.0 + st[4].abs()));
            assert!((p.sigma_rr[k] - st[3]).abs() < 1e-9 * (1.0 + st[3].abs()));
        }
    }

    /// Imposing the force found at a depth gives that depth back.
    #[test]
    fn force_control_inverts_depth_control() {
        let m = MembraneShell::default();
        let s = m.solve_depth(3.0, None).expect("converges");
        let back = m.solve_force(s.force, Some(&s)).expect("converges");
        assert!((back.delta - 3.0).abs() < 1e-7, "Δ = {}", back.delta);
    }

    /// Far from the indenter the state is the exact solution Z = 0, Ψ = ρ/2 − F/(2πρ).
    #[test]
    fn far_field_is_the_exact_outer_solution() {
        let s = MembraneShell::default()
            .solve_depth(4.0, None)
            .expect("converges");
        // The departure decays like e^{-√2 ρ} beyond the ridge (ρ ≈ 2): ~1e-11 at ρ = 20,
        // below the interpolation error of a solution at tol = 1e-6.
        let rho = 20.0;
        let st = s.state(rho);
        let psi0 = 0.5 * rho - s.force / (2.0 * PI * rho);
        assert!(st[0].abs() < 1e-7, "Z = {}", st[0]);
        assert!((st[2] / psi0 - 1.0).abs() < 1e-7, "Ψ = {} vs {psi0}", st[2]);
    }
}
