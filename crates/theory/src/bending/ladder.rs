//! The solve ladder of the shell with bending: the initial mesh, the guesses (from nothing,
//! or from a previous solution at another depth, force or τ), one collocation solve
//! ([`BendingShell::attempt`]), the profiles and the hoop-stress minimum of a solution
//! ([`BendingShell::finish`]), and the continuation that reaches a depth or force a direct
//! solve cannot ([`BendingShell::solve_controlled`]).

use super::equations::{beta, phi, stresses, ShellProblem, ID, IM, IP, ITH, IZ};
use super::{linear_stiffness, BendingShell, BendingSolution};
use crate::model::{Control, Profiles};
use crate::roots::brent_bracketed;
use crate::TheoryError;
use shellindent_bvp::{solve, Guess, Options, Solution};
use std::f64::consts::PI;

/// Above this τ a solve without a guess continues in τ from here.
pub(super) const TAU_DIRECT: f64 = 300.0;

/// Largest mesh of one solve.
pub(super) const MAX_NODES: usize = 50_000;

impl BendingShell {
    /// The initial mesh in s = ln ρ: geometric in ρ (steps of 0.25 in s) from ρ₀ until the
    /// step in ρ reaches `hmax`, then uniform in ρ up to ρ∞.
    fn initial_mesh(&self, rho_inf: f64) -> Vec<f64> {
        let hmax = (0.25 / self.slowest_decay_rate()).min(0.25);
        let mut s = vec![self.core_radius().ln()];
        loop {
            let last = s[s.len() - 1].exp();
            let step = (last * (0.25f64.exp() - 1.0)).min(hmax);
            if last + step >= rho_inf - 0.5 * step {
                break;
            }
            s.push((last + step).ln());
        }
        s.push(rho_inf.ln());
        s
    }

    pub(super) fn problem(&self, control: Control) -> ShellProblem {
        ShellProblem {
            tau: self.tau,
            s0: self.core_radius().ln(),
            rho_inf: self.rho_inf_for(control),
            control,
            m_scale: 1.0,
        }
    }

    /// A guess from nothing: `Z = −Δ(1 + bρ)e^{−bρ}` with the linear stiffness.
    fn fresh_guess(&self, control: Control, problem: &ShellProblem) -> Guess {
        let k = linear_stiffness(self.tau);
        let (delta, force) = match control {
            Control::Depth(d) => (d, k * d),
            Control::Force(f) => (f / k, f),
        };
        let b = self.slowest_decay_rate().min(2.0);
        let x = self.initial_mesh(problem.rho_inf);
        let p = match control {
            Control::Depth(_) => vec![force],
            Control::Force(_) => vec![delta],
        };
        Guess::from_fn(x, p, |s| {
            let r = s.exp();
            let e = (-b * r).exp();
            let z = -delta * (1.0 + b * r) * e;
            let th = delta * b * b * r * e;
            let m = delta * b * b * (2.0 - b * r) * e;
            vec![z, th, m, 0.0, 0.0]
        })
    }

    /// A guess from a previous solution (any τ, Δ, ρ∞): its fields, with Z, θ, M and F
    /// scaled by the ratio of the prescribed quantities; outside its interval, the nearest
    /// end's values (core) or the exact membrane far field.
    fn guess_from(
        &self,
        prev: &BendingSolution,
        control: Control,
        problem: &ShellProblem,
    ) -> Guess {
        let ratio = match control {
            Control::Depth(d) => d / prev.delta,
            Control::Force(f) => f / prev.force,
        };
        let force = prev.force * ratio;
        let delta = prev.delta * ratio;
        let (pa, pb) = prev.raw.interpolant.domain();
        // A fresh initial mesh, not the previous (refined) one: refinement only adds nodes,
        // and features that move with Δ would otherwise accumulate them.
        let x = self.initial_mesh(problem.rho_inf);
        let p = match control {
            Control::Depth(_) => vec![force],
            Control::Force(_) => vec![delta],
        };
        Guess::from_fn(x, p, |s| {
            if s > pb {
                // The exact membrane far field: all deviation variables vanish.
                return vec![0.0; 5];
            }
            let y = prev.raw.eval(s.max(pa));
            vec![ratio * y[IZ], ratio * y[ITH], ratio * y[IM], y[IP], y[ID]]
        })
    }

    pub(super) fn attempt(
        &self,
        control: Control,
        guess: Option<&BendingSolution>,
        max_nodes: usize,
    ) -> Result<BendingSolution, TheoryError> {
        let problem = self.problem(control);
        let g = match guess {
            Some(prev) => self.guess_from(prev, control, &problem),
            None => self.fresh_guess(control, &problem),
        };
        let opt = Options {
            tol: self.tol,
            max_nodes,
            ..Default::default()
        };
        let sol = solve(&problem, g, &opt)?;
        let finite = sol.p.iter().chain(&sol.y).all(|v| v.is_finite());
        if !sol.converged() || !finite {
            return Err(TheoryError::not_converged(
                format!(
                    "the shell with bending (τ = {}) at {}",
                    self.tau,
                    control.describe()
                ),
                &sol,
            ));
        }
        let (delta, force) = match control {
            Control::Depth(d) => (d, sol.p[0]),
            Control::Force(f) => (sol.p[0], f),
        };
        if !(force > 0.0 && delta > 0.0) {
            return Err(TheoryError::NonPhysical(format!(
                "the solver for the shell with bending (τ = {}) at {} converged to a non-physical branch (Δ = {delta}, F = {force}; {} nodes)",
                self.tau,
                control.describe(),
                sol.stats.nodes
            )));
        }
        Ok(self.finish(sol, delta, force, problem.rho_inf))
    }

    /// The solution's profiles on its mesh (with the limits at ρ = 0 first) and the minimum
    /// of its hoop stress.
    fn finish(&self, sol: Solution, delta: f64, force: f64, rho_inf: f64) -> BendingSolution {
        let n = 5;
        let mut prof = Profiles::default();
        // ρ = 0: the limits (Z = −Δ, Z' = 0, σ_rr = σ_θθ = P(0) ≈ P(ρ₀), u_r = 0).
        let (p0, _) = stresses(force, sol.x[0].exp(), sol.y[IP], sol.y[ID]);
        prof.push(0.0, -delta, 0.0, 0.0, p0, p0, 0.0);
        for (i, &s) in sol.x.iter().enumerate() {
            let r = s.exp();
            let y = &sol.y[i * n..(i + 1) * n];
            let (pp, dd) = stresses(force, r, y[IP], y[ID]);
            let q = pp + dd;
            prof.push(
                r,
                y[IZ],
                y[ITH],
                r * pp,
                pp,
                q,
                r * (q - self.nu * pp - y[IZ]),
            );
        }
        // Minimum hoop stress: the smallest nodal value, refined by Brent's method on the
        // root of dQ/ds over the neighbouring intervals of the C¹ cubic.
        let stt = &prof.sigma_tt;
        let (imin, _) =
            stt.iter()
                .enumerate()
                .skip(1)
                .fold(
                    (1, f64::INFINITY),
                    |(bi, bv), (i, &v)| if v < bv { (i, v) } else { (bi, bv) },
                );
        let (mut at, mut min) = (prof.rho[imin], stt[imin]);
        let k = imin - 1; // index in sol.x
                          // dQ/ds = dp̃/ds + dd̃/ds − a d(φ + β)/ds.
        let a = force / (2.0 * PI);
        let dq = |s: f64| {
            let d = sol.interpolant.derivative(s);
            let r = s.exp();
            let hh = 1e-6;
            let fb = |x: f64| phi(x) + beta(x);
            let dfb = (fb(r * (1.0 + hh)) - fb(r * (1.0 - hh))) / (2.0 * hh);
            d[IP] + d[ID] - a * dfb
        };
        let last = sol.x.len() - 1;
        for (lo, hi) in [(k.saturating_sub(1), k), (k, (k + 1).min(last))] {
            if lo == hi {
                continue;
            }
            let (a, b) = (sol.x[lo], sol.x[hi]);
            let (da, db) = (dq(a), dq(b));
            if !(da < 0.0 && db > 0.0) {
                continue;
            }
            let Ok(root) = brent_bracketed(
                |s| Ok::<f64, std::convert::Infallible>(dq(s)),
                (a, da),
                (b, db),
                1e-15,
                100,
            ) else {
                continue;
            };
            let sm = root.x;
            let y = sol.interpolant.eval(sm);
            let (pp, dd) = stresses(force, sm.exp(), y[IP], y[ID]);
            let v = pp + dd;
            if v < min {
                min = v;
                at = sm.exp();
            }
        }
        BendingSolution {
            tau: self.tau,
            nu: self.nu,
            delta,
            force,
            rho_inf,
            profile: prof,
            min_hoop_stress: min,
            min_hoop_at: at,
            status: sol.status,
            message: sol.message.clone(),
            stats: sol.stats.clone(),
            raw: sol,
        }
    }

    /// Solve with a prescribed quantity: directly from the guess, and where that fails by
    /// the continuation driver ([`crate::continuation::march`], steps of at most 25 %) from
    /// the guess's value (or from a small value when there is no guess, or the guess has
    /// another τ) towards the target. Without a guess a large τ is first reached by
    /// continuation in τ from [`TAU_DIRECT`] in factors of 3.
    pub(super) fn solve_controlled(
        &self,
        target: Control,
        guess: Option<&BendingSolution>,
    ) -> Result<BendingSolution, TheoryError> {
        // Without a guess, a large τ is reached by continuation in τ from TAU_DIRECT
        // (factors of 3): a fresh guess has no bending layer and costs many more rounds.
        if guess.is_none() && self.tau > TAU_DIRECT {
            let at = |t: f64| BendingShell {
                tau: t,
                ..self.clone()
            };
            let first = at(TAU_DIRECT).solve_controlled(target, None)?;
            return crate::continuation::march(
                first,
                self.tau,
                3.0,
                |s| s.tau,
                |s, t| at(t).solve_controlled(target, Some(s)),
            );
        }
        let first_err = match self.attempt(target, guess, MAX_NODES) {
            Ok(s) => return Ok(s),
            Err(e) if retryable(&e) => e,
            Err(e) => return Err(e),
        };
        let value = |s: &BendingSolution| match target {
            Control::Depth(_) => s.delta,
            Control::Force(_) => s.force,
        };
        let goal = target.value();
        // Starting point of the ladder.
        let current = match guess {
            Some(g) if g.tau == self.tau => g.clone(),
            _ => {
                let mut v0 = goal.min(match target {
                    Control::Depth(_) => 0.05,
                    Control::Force(_) => 0.05 * linear_stiffness(self.tau),
                });
                let mut start = None;
                for _ in 0..6 {
                    match self.attempt(target.with_value(v0), None, MAX_NODES) {
                        Ok(s) => {
                            start = Some(s);
                            break;
                        }
                        Err(e) if retryable(&e) => v0 *= 0.1,
                        Err(e) => return Err(e),
                    }
                }
                match start {
                    Some(s) => s,
                    None => return Err(first_err),
                }
            }
        };
        crate::continuation::march(current, goal, 1.25, value, |cur, next| {
            // A failing step is abandoned early: a converged neighbour needs about as many
            // nodes as the current solution.
            let budget = (10 * cur.stats.nodes).clamp(5_000, MAX_NODES);
            self.attempt(target.with_value(next), Some(cur), budget)
        })
    }
}

/// A failure that a smaller continuation step may cure.
fn retryable(e: &TheoryError) -> bool {
    matches!(
        e,
        TheoryError::NotConverged { .. } | TheoryError::NonPhysical(_)
    )
}
