//! Starting states of the membrane model and its continuation in depth: the cold guess (the
//! linear membrane's decay with the Föppl core), the warm guess from a previous depth, the
//! secant predictor through the last two, and, past mirror buckling, the similarity
//! predictor that moves the ridge of the inverted cap with the depth; on meshes carried over
//! from the previous solution.

use super::{core, Control, MembraneShell, MembraneSolution};
use crate::TheoryError;
use shellindent_bvp::Guess;

/// A mesh cut or extended to end at `end`: nodes beyond are dropped, and past the old end
/// nodes are added with the last spacing, growing by 10% each.
pub(crate) fn extend_mesh(x: &[f64], end: f64) -> Vec<f64> {
    let mut out: Vec<f64> = x
        .iter()
        .copied()
        .take_while(|&t| t < end * (1.0 - 1e-12))
        .collect();
    let last = out.last().copied().unwrap_or(0.0);
    let mut h = if x.len() >= 2 {
        (x[x.len() - 1] - x[x.len() - 2]).max((end - last) * 1e-3)
    } else {
        end - last
    };
    let mut t = last;
    while t + h < end - 0.5 * h {
        t += h;
        out.push(t);
        h *= 1.1;
    }
    out.push(end);
    out
}

/// The depth from which a continuation step starts from the mirror-buckling similarity
/// predictor ([`MembraneShell::similarity_guess`]; below, the inverted cap and its ridge
/// have not formed and the other predictors are better). Measured (CPU, loaded 2-core
/// machine): with 100, `axisym --delta 1000` 0.35 s and `--delta 10000` 0.52 s (0.48 s and
/// 0.68 s from 30; 1.47 s and 16.8 s without the predictor), `--sweep 0.05:1000:40 --log`
/// 0.16 s (0.21 s from 30), `--sweep 0.05:10000:60 --log` 0.42 s (0.41 s from 30).
const SIMILARITY_FROM: f64 = 100.0;

impl MembraneShell {
    /// A rough starting state at depth Δ: the linear membrane's decay and the Föppl core.
    fn cold_guess(&self, delta: f64, rho_inf: f64) -> Guess {
        let force = delta * (1.0 + 0.1 * delta);
        let t_inf = rho_inf.powf(2.0 / 3.0);
        let m = 60;
        let x: Vec<f64> = (0..m)
            .map(|i| t_inf * (i as f64 / (m - 1) as f64).powi(2))
            .collect();
        // W = a e^{−t²} + (t/2)(1 − e^{−t²}): the core value at the indenter, smooth in the
        // variables of the core (W − a = O(t²)), and exactly the far field W = t/2 (Ψ = ρ/2)
        // beyond; U = (2W + tW_t)/3 satisfies the W-equation exactly, which makes σ
        // consistent (σ(0) = 0).
        let a = core::core_coefficient(force);
        Guess::from_fn(x, vec![force], |t| {
            let rho = t.powf(1.5);
            let z = -delta * (-(2f64).sqrt() * rho).exp();
            if t == 0.0 {
                return vec![z, -a, 0.0];
            }
            let e = (-t * t).exp();
            let w = a * e + 0.5 * t * (1.0 - e);
            let dw = -2.0 * a * t * e + 0.5 * (1.0 - e) + t * t * e;
            let u = (2.0 * w + t * dw) / 3.0;
            core::unknowns(t, z, w, u, force).to_vec()
        })
    }

    /// A previous solution as the guess on a new truncation radius: its mesh is kept where it
    /// fits and extended (or cut) at the far end, where the state is the flat far field.
    /// Deflection and force are scaled by the ratio of the depths, a first-order predictor.
    fn warm_guess(&self, prev: &MembraneSolution, control: Control, rho_inf: f64) -> Guess {
        let t_inf = rho_inf.powf(2.0 / 3.0);
        let ratio = match control {
            Control::Depth(d) => d / prev.delta,
            Control::Force(f) => f / prev.force,
        };
        let p = match control {
            Control::Depth(_) => vec![prev.force * ratio],
            Control::Force(_) => vec![prev.delta * ratio],
        };
        let x_prev = prev.bvp.coarsened_mesh(self.tol);
        Guess {
            x: extend_mesh(&x_prev, t_inf),
            y: vec![],
            p,
        }
        .filled(|t| {
            // The variables (Z, ω, σ) carry the core coefficient a(F) implicitly: they keep.
            let mut y = prev.bvp.eval(t.min(prev.bvp.x[prev.bvp.x.len() - 1]));
            y[0] *= ratio;
            y
        })
    }

    /// The secant predictor at depth Δ from the last two solutions of a sweep: the state
    /// and F extrapolated linearly in Δ through `prev` and `older`, on the mesh of `prev`
    /// (coarsened where its residual allows, extended to the new truncation radius).
    /// `None` when the step is more than twice the last one (the extrapolation would not
    /// be better than [`Self::warm_guess`]).
    fn secant_guess(
        &self,
        prev: &MembraneSolution,
        older: &MembraneSolution,
        delta: f64,
        rho_inf: f64,
    ) -> Option<Guess> {
        let r = (delta - prev.delta) / (prev.delta - older.delta);
        if !(r.is_finite() && r.abs() <= 2.0) {
            return None;
        }
        let t_inf = rho_inf.powf(2.0 / 3.0);
        let (end_p, end_o) = (
            prev.bvp.x[prev.bvp.x.len() - 1],
            older.bvp.x[older.bvp.x.len() - 1],
        );
        let x_prev = prev.bvp.coarsened_mesh(self.tol);
        Some(
            Guess {
                x: extend_mesh(&x_prev, t_inf),
                y: vec![],
                p: vec![prev.force + r * (prev.force - older.force)],
            }
            .filled(|t| {
                let a = prev.bvp.eval(t.min(end_p));
                let b = older.bvp.eval(t.min(end_o));
                a.iter().zip(&b).map(|(a, b)| a + r * (a - b)).collect()
            }),
        )
    }

    /// The mirror-buckling similarity predictor at depth Δ from the solution `prev` at Δ₀.
    ///
    /// Past mirror buckling the shell is, away from the indenter and the ridge, the inverted
    /// cap `Φ = (F/π − η)/2`, `Z = η − F/π` inside `η = F/π` and the far field
    /// `Φ = (η − F/π)/2`, `Z = 0` outside (both exact solutions of (2) of [`super`], with
    /// `dZ/dη = 1` and `0`; `Φ = ρΨ`, `η = ρ²`). Both, and the first integral
    /// `dZ/dη = 1/2 + (F/π − η)/(4Φ)` itself, are invariant under
    ///
    /// ```text
    ///   η → κη,   Φ → κΦ,   Z → κZ,   F → κF,   κ = Δ/Δ₀,
    /// ```
    ///
    /// and `Z(0) = −Δ` follows. Only compatibility, `Φ'' = (1/8)[1 − ((F/π − η)/(2Φ))²]`,
    /// is off: its left side scales by 1/κ, so the mapped state misses it only where Φ''
    /// is not small, in the core (η ≲ √Δ, where Φ ≈ aη^{2/3}) and across the ridge at
    /// η = F/π. There Φ = O(1) ≪ Δ and `Φ'' ≈ (1/8)(1 − s²/(4Φ²))` (s = η − F/π), which is
    /// free of Δ: the ridge has a fixed width in η (Φ' turns from −1/2 to 1/2 with
    /// Φ'' ≤ 1/8, so over at least 8; measured: σ_θθ = 2Φ' − Φ/η goes from −1/2 to 1/2 over
    /// Δη ≈ 4.5 at Δ = 300 … 10⁴, i.e. 0.137 → 0.022 in ρ), ∝ Δ^{-1/2} in ρ and ∝ Δ^{-2/3}
    /// in t. The mapped ridge sits where the new one is (up to the drift of F/Δ), with a
    /// width off by κ, which Newton corrects (median 10 iterations per depth, all rounds, on
    /// `--sweep 0.05:10000:60 --log`); the unmapped predictors leave the ridge at the old
    /// place, (κ − 1)Δ away in η, hundreds of widths at Δ = 10³.
    ///
    /// In the unknowns of [`crate::point_load_core`] (t = η^{1/3}; `Φ = t²W`,
    /// `W = χa + t²ω`, `U = t dΦ/dη = χN + t²(σ + 8ω)/3`): W and U scale by κ^{1/3}, so
    /// `y(t) = (κZ, κ^{-1/3}ω, κ^{-1/3}σ)(κ^{-1/3}t)` (exact where χ = 1/(1 + t⁶) is
    /// negligible; in the core the terms in χ take the new a(F) and N, which Newton corrects).
    /// The mesh is the previous one scaled by κ^{1/3} (coarsened where its residual allows),
    /// cut or extended at the new truncation radius; F is κF₀, or, with an `older` solution
    /// at Δ₁, F/Δ extrapolated linearly in ln Δ.
    pub(super) fn similarity_guess(
        &self,
        prev: &MembraneSolution,
        older: Option<&MembraneSolution>,
        delta: f64,
        rho_inf: f64,
    ) -> Guess {
        let kappa = delta / prev.delta;
        let c = kappa.cbrt();
        let t_inf = rho_inf.powf(2.0 / 3.0);
        let end = prev.bvp.x[prev.bvp.x.len() - 1];
        let k0 = prev.force / prev.delta;
        let k = match older {
            Some(o) if o.delta != prev.delta => {
                let r = (delta / prev.delta).ln() / (prev.delta / o.delta).ln();
                let k1 = o.force / o.delta;
                if r.is_finite() && r.abs() <= 2.0 {
                    k0 + r * (k0 - k1)
                } else {
                    k0
                }
            }
            _ => k0,
        };
        let x: Vec<f64> = prev
            .bvp
            .coarsened_mesh(self.tol)
            .iter()
            .map(|&t| t * c)
            .collect();
        Guess {
            x: extend_mesh(&x, t_inf),
            y: vec![],
            p: vec![k * delta],
        }
        .filled(|t| {
            let y = prev.bvp.eval((t / c).min(end));
            vec![kappa * y[0], y[1] / c, y[2] / c]
        })
    }

    /// Continuation in depth from `prev` to Δ in steps of at most a factor 1.5, each from
    /// the similarity predictor (from Δ = [`SIMILARITY_FROM`] on), else, or if Newton fails
    /// from it, the secant predictor through the last two states where there are two, else
    /// [`Self::warm_guess`]; the attempts are capped in nodes ([`MembraneShell::solve_attempt`]).
    pub(super) fn march_depth(
        &self,
        prev: &MembraneSolution,
        older: Option<&MembraneSolution>,
        delta: f64,
    ) -> Result<MembraneSolution, TheoryError> {
        crate::continuation::march_secant(
            prev.clone(),
            older.cloned(),
            delta,
            1.5,
            |s| s.delta,
            |s, o, d| {
                let c = Control::Depth(d);
                let r = self.truncation(d);
                if s.delta >= SIMILARITY_FROM {
                    if let Ok(sol) = self.solve_attempt(c, r, self.similarity_guess(s, o, d, r)) {
                        return Ok(sol);
                    }
                }
                if let Some(g) = o.and_then(|o| self.secant_guess(s, o, d, r)) {
                    if let Ok(sol) = self.solve_attempt(c, r, g) {
                        return Ok(sol);
                    }
                }
                self.solve_attempt(c, r, self.warm_guess(s, c, r))
            },
        )
    }

    pub(super) fn solve_control(
        &self,
        control: Control,
        delta_est: f64,
        previous: Option<&MembraneSolution>,
    ) -> Result<MembraneSolution, TheoryError> {
        let rho_inf = self.truncation(delta_est);
        if let Some(prev) = previous {
            let g = self.warm_guess(prev, control, rho_inf);
            if let Ok(s) = self.solve_attempt(control, rho_inf, g) {
                return Ok(s);
            }
        }
        // Continuation in depth from Δ = 0.5.
        let start = 0.5f64.min(delta_est);
        let first = self.solve_with(
            Control::Depth(start),
            self.truncation(start),
            self.cold_guess(start, self.truncation(start)),
        )?;
        let reach = match control {
            Control::Depth(d) => d,
            Control::Force(_) => delta_est,
        };
        let near = crate::continuation::march(
            first,
            reach,
            1.5,
            |s| s.delta,
            |s, d| {
                let c = Control::Depth(d);
                let r = self.truncation(d);
                if s.delta >= SIMILARITY_FROM {
                    let g = self.similarity_guess(s, None, d, r);
                    if let Ok(sol) = self.solve_attempt(c, r, g) {
                        return Ok(sol);
                    }
                }
                self.solve_attempt(c, r, self.warm_guess(s, c, r))
            },
        )?;
        match control {
            Control::Depth(_) => Ok(near),
            Control::Force(_) => {
                self.solve_with(control, rho_inf, self.warm_guess(&near, control, rho_inf))
            }
        }
    }
}
