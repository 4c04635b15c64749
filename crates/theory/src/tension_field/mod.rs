//! The wrinkled shell in tension-field (far-from-threshold) theory: main text eqs.
//! (FTzeta)–(FTclosure), SI sections "The wrinkled region", "Matching boundary conditions"
//! and "The final condition".
//!
//! # Regions
//!
//! - **Inner tensile core** `0 < ρ < L_I`: the membrane equations with the point force, in
//!   the regular variables `t = ρ^{2/3}`, `(Z, W, U)` of [`crate::membrane`].
//! - **Wrinkled annulus** `L_I < ρ < L_O`: the hoop stress has collapsed, `σ_θθ = 0`, so
//!   `Ψ = C` (SI eq. (9) [WrinkledSrr]) and vertical force balance, integrated as in the tensile
//!   regions (`ρΨ − ΨZ' = ρ²/2 − F/2π`), is explicit:
//!   `Z' = ρ − ρ²/(2C) + F/(2πC)`, which is main text eq. (5) [FTzeta] differentiated. No
//!   equation is integrated numerically there.
//! - **Outer tensile region** `ρ > L_O`: the membrane equations in ρ, `y = (Z, Ψ, Ψ')`,
//!   out to the asymptotic far-field conditions of [`crate::membrane`] at `ρ_∞`.
//!
//! Unknown parameters `(F, C, L_I, L_O)`.
//!
//! # Matching and the closure condition
//!
//! `Ψ = C` and `Ψ' = 0` on both sides of the annulus (continuity of σ_rr and σ_θθ). Since
//! `Z' = ρ + (F/π − ρ²)/(2Ψ)` in every region, continuity of `Ψ` makes `Z'` continuous too.
//! Continuity of `Z` across the annulus reads `Z(L_O) − Z(L_I) = ∫_{L_I}^{L_O} Z' dρ`.
//!
//! Continuity of the radial displacement gives the last condition (SI "The final
//! condition"; derived here in the dimensionless variables of SI eq. (1) [ndim:p>0]). The strains
//! (SI eqs. (56) [epsrr], (57) [epsqq]) are, with `U_r = u_r Y/(pRℓ_p)` (see [`crate::scales`]),
//!
//! ```text
//!   ε_rr Y/(pR) = U_r' + Z'²/2 + Z = σ_rr − νσ_θθ,
//!   ε_θθ Y/(pR) = U_r/ρ + Z        = σ_θθ − νσ_rr.
//! ```
//!
//! In a tensile region the second gives `U_r = ρΨ' − νΨ − ρZ`, so at both edges of the
//! annulus (`Ψ = C`, `Ψ' = 0`) `U_r = −νC − ρZ`. In the annulus the hoop strain is taken up
//! by the wrinkles and only the first holds, with `σ_rr = C/ρ`, `σ_θθ = 0`:
//! `U_r' = C/ρ − Z'²/2 − Z`. Integrating it across the annulus and equating with the edge
//! values:
//!
//! ```text
//!   L_I Z(L_I) − L_O Z(L_O) = C ln(L_O/L_I) − ∫ (Z'²/2 + Z) dρ,
//! ```
//!
//! and with `∫ Z dρ = [ρZ] − ∫ ρZ' dρ` (by parts) the boundary terms cancel:
//!
//! ```text
//!   C ln(L_O/L_I) = ∫_{L_I}^{L_O} (Z'²/2 − ρ Z') dρ,                              (closure)
//! ```
//!
//! main text eq. (8) (FTclosure) and the SI's eq. (63) [dispcondition] ("The final condition") in dimensionless form (there `C/Y` and `r/R` mix the two
//! notations), independent of ν. With `a = F/(2πC)` and `b = 1/(2C)`, `Z' = a + ρ − bρ²` and
//! the integrand has the primitive `a²ρ/2 − ρ³/6 − abρ³/3 + b²ρ⁵/10`.
//!
//! # The closure as a mean (why the zero-width annulus is not a solution)
//!
//! As written, (closure) is satisfied by `L_I = L_O` for any state: both sides vanish. With
//! `L_I = L_O = L` the other conditions reduce to an axisymmetric membrane solution with
//! `Ψ'(L) = σ_θθ(L) = 0`, which exists at every Δ > Δ_c (the ends of the axisymmetric
//! compressive zone), so the solver could — and near the onset did — return a wrinkled
//! annulus of zero width. The condition imposed is therefore (closure) divided by
//! `L_O − L_I`, both sides read as means over the annulus:
//!
//! ```text
//!   C ⟨1/ρ⟩ = ⟨Z'²/2 − ρZ'⟩,   ⟨g⟩ = (L_O − L_I)⁻¹ ∫_{L_I}^{L_O} g dρ,          (mean closure)
//! ```
//!
//! with `⟨1/ρ⟩ = 2 artanh(x)/(x(L_O + L_I))`, `x = (L_O − L_I)/(L_O + L_I)`, and the
//! polynomial mean from `(L_O^k − L_I^k)/(L_O − L_I) = Σ_{j<k} L_I^j L_O^{k−1−j}`: no
//! difference of nearly equal numbers, so it stays well conditioned as `L_O − L_I → 0`.
//! For `L_O > L_I` it has exactly the roots of (closure). At `L_O = L_I = L` it becomes
//! `C/L = Z'²/2 − LZ'`, and with `Ψ = C`, `Ψ' = 0` this is `Ψ'' = 0` in the tensile
//! equation `Ψ'' = −Ψ'/ρ + Ψ/ρ² + Z' − Z'²/(2ρ)`: the hoop stress would have a double zero
//! at `L`. That is the onset condition (σ_θθ of the axisymmetric shell touching zero at
//! ρ_c, Δ = Δ_c); above the onset the zeros of σ_θθ are simple, so the zero-width state is
//! no longer a root, and the annulus that grows out of ρ_c has width ∝ (Δ − Δ_c)^{1/2}.
//!
//! Boundary conditions (10 for 6 equations and 4 parameters): `Z(0) = −Δ`, the Föppl core
//! condition at `t = 0`, `Ψ(L_I⁻) = C`, `σ_θθ(L_I⁻) = 0`, Z-continuity, `Ψ(L_O⁺) = C`,
//! `Ψ'(L_O⁺) = 0`, the mean closure, and the two far-field conditions.

mod annulus;
mod solution;

pub use annulus::Annulus;
pub use solution::TensionFieldSolution;

use crate::membrane::{far_field, MembraneShell};
use crate::model::{check_poisson, solver_options, Control, Model};
use crate::point_load_core as core;
use crate::TheoryError;
use shellindent_bvp::multipoint::{Multipoint, MultipointProblem};
use shellindent_bvp::{solve, Guess};
use std::f64::consts::PI;

/// The parameters' order in the collocation problem.
const F: usize = 0;
const C: usize = 1;
const LI: usize = 2;
const LO: usize = 3;

/// The tension-field collocation problem at depth Δ.
pub struct TensionFieldProblem {
    pub delta: f64,
    /// Truncation radius ρ_∞ of the outer region.
    pub rho_inf: f64,
}

impl MultipointProblem for TensionFieldProblem {
    fn regions(&self) -> usize {
        2
    }
    fn dimension(&self, _region: usize) -> usize {
        3
    }
    fn parameters(&self) -> usize {
        4
    }
    fn intervals(&self, p: &[f64], ends: &mut [(f64, f64)]) {
        ends[0] = (0.0, p[LI].abs().powf(2.0 / 3.0));
        ends[1] = (p[LO], self.rho_inf);
    }
    fn rhs(&self, region: usize, x: f64, y: &[f64], p: &[f64], f: &mut [f64]) {
        let force = p[F];
        if region == 0 {
            core::rhs(x, y, force, f);
        } else {
            outer_rhs(x, y, force, f);
        }
    }
    fn rhs_jacobian(
        &self,
        region: usize,
        x: f64,
        y: &[f64],
        p: &[f64],
        dfdy: &mut [f64],
        dfdp: &mut [f64],
    ) -> bool {
        let force = p[F];
        let mut df = [0.0; 3];
        if region == 0 {
            core::jacobian(x, y, force, dfdy, &mut df);
        } else {
            outer_jacobian(x, y, force, dfdy, &mut df);
        }
        dfdp.iter_mut().for_each(|v| *v = 0.0);
        for r in 0..3 {
            dfdp[r * 4 + F] = df[r];
        }
        true
    }
    fn singular_term(&self) -> Option<Vec<f64>> {
        Some(core::SINGULAR_TERM.to_vec())
    }
    fn bc(&self, left: &[&[f64]], right: &[&[f64]], p: &[f64], g: &mut [f64]) {
        let (force, c, l_i, l_o) = (p[F], p[C], p[LI], p[LO]);
        let (core_y, edge_i) = (left[0], right[0]);
        let (edge_o, far) = (left[1], right[1]);
        let t_i = l_i.abs().powf(2.0 / 3.0);
        let ann = Annulus { force, c };
        g[0] = core_y[0] + self.delta;
        g[1] = core_y[2];
        g[2] = t_i.sqrt() * core::physical(t_i, edge_i, force)[1] - c;
        g[3] = core::hoop_times_t(t_i, edge_i, force);
        g[4] = edge_o[0] - edge_i[0] - (ann.rise(l_o) - ann.rise(l_i));
        g[5] = edge_o[1] - c;
        g[6] = edge_o[2];
        g[7] = ann.mean_closure(l_i, l_o);
        let ff = far_field(self.rho_inf, far[0], far[1], far[2], force);
        g[8] = ff[0];
        g[9] = ff[1];
    }
}

/// Outer membrane equations in ρ: `y = (Z, Ψ, Ψ')`,
/// `Z' = ρ + (F/π − ρ²)/(2Ψ)`, `Ψ'' = −Ψ'/ρ + Ψ/ρ² + Z' − Z'²/(2ρ)` (SI eq. (7) [fvk2:mem]).
fn outer_rhs(rho: f64, y: &[f64], force: f64, f: &mut [f64]) {
    let (psi, dpsi) = (y[1], y[2]);
    let zp = rho + (force / PI - rho * rho) / (2.0 * psi);
    f[0] = zp;
    f[1] = dpsi;
    f[2] = -dpsi / rho + psi / (rho * rho) + zp - zp * zp / (2.0 * rho);
}

fn outer_jacobian(rho: f64, y: &[f64], force: f64, dy: &mut [f64], df: &mut [f64]) {
    let psi = y[1];
    let g = force / PI - rho * rho;
    let zp = rho + g / (2.0 * psi);
    let dzp_dpsi = -g / (2.0 * psi * psi);
    let dzp_df = 1.0 / (2.0 * PI * psi);
    let dq_dzp = 1.0 - zp / rho;
    dy.iter_mut().for_each(|v| *v = 0.0);
    dy[1] = dzp_dpsi;
    dy[5] = 1.0;
    dy[7] = 1.0 / (rho * rho) + dq_dzp * dzp_dpsi;
    dy[8] = -1.0 / rho;
    df[0] = dzp_df;
    df[1] = 0.0;
    df[2] = dq_dzp * dzp_df;
}

/// The tension-field model.
#[derive(Debug, Clone, Copy)]
pub struct TensionField {
    pub tol: f64,
    /// Poisson's ratio ν (enters the radial displacement only; default 0.3).
    pub nu: f64,
    /// Length of the outer region beyond L_O (default 30: the deflection decays like
    /// `e^{−√2(ρ−L_O)}`).
    pub outer_length: f64,
}

impl Default for TensionField {
    fn default() -> Self {
        TensionField {
            tol: 1e-6,
            nu: 0.3,
            outer_length: 30.0,
        }
    }
}

/// The discretization: the sixth-order method (issue 11 item 3, the faster at the accuracy
/// asked). Measured on `ft --sweep 2.6:1000:200 --log` (CPU user time, this 2-core machine):
/// 0.29 → 0.18 s at tol 1e-6 and 1.64 → 0.32 s at tol 1e-8 (57 596 → 18 122 and
/// 282 712 → 38 908 nodes summed), with F, C, L_I and L_O at Δ = 3, 5, 10, 100, 1000 at least
/// as close to the references (D) as with the fourth-order method at tol 1e-4, 1e-6, 1e-8.
const METHOD: shellindent_bvp::Method = shellindent_bvp::Method::Mirk6;

/// Δ_c of the membrane model, computed once per process.
pub fn onset_depth() -> Result<f64, TheoryError> {
    static ONSET: std::sync::OnceLock<Result<f64, TheoryError>> = std::sync::OnceLock::new();
    ONSET
        .get_or_init(|| MembraneShell::default().onset(1e-10).map(|o| o.delta_c))
        .clone()
}

impl TensionField {
    fn finish(
        &self,
        delta: f64,
        rho_inf: f64,
        guess: Guess,
    ) -> Result<TensionFieldSolution, TheoryError> {
        let pb = TensionFieldProblem { delta, rho_inf };
        let mp = Multipoint::new(&pb);
        let sol = solve(&mp, guess, &solver_options(self.tol, METHOD))?;
        if !sol.converged() {
            return Err(TheoryError::not_converged(
                format!("the tension-field shell at Δ = {delta}"),
                &sol,
            ));
        }
        let p = &sol.p;
        if !(p[LI] > 0.0 && p[LO] > p[LI] && p[C] > 0.0) {
            return Err(TheoryError::NonPhysical(format!(
                "the tension-field solver reached a non-physical state at Δ = {delta}: L_I = {}, L_O = {}, C = {}",
                p[LI], p[LO], p[C]
            )));
        }
        Ok(TensionFieldSolution {
            delta,
            force: p[F],
            c: p[C],
            l_inner: p[LI],
            l_outer: p[LO],
            rho_inf,
            nu: self.nu,
            bvp: sol,
        })
    }

    /// The first wrinkled state, just above the onset, from the axisymmetric membrane
    /// solution: L_I and L_O at the ends of its compressive annulus, C the mean of Ψ there.
    fn first_wrinkled_state(&self, delta: f64) -> Result<TensionFieldSolution, TheoryError> {
        let axi = MembraneShell::default().solve_depth(delta, None)?;
        let (r1, r2) = axi.compressive_zone().ok_or_else(|| {
            TheoryError::NotApplicable(format!(
                "the axisymmetric shell is not compressed at Δ = {delta}"
            ))
        })?;
        let c = 0.5 * (axi.state(r1)[2] + axi.state(r2)[2]);
        let rho_inf = r2 + self.outer_length;
        let pb = TensionFieldProblem { delta, rho_inf };
        let mp = Multipoint::new(&pb);
        let s: Vec<f64> = (0..41).map(|i| (i as f64 / 40.0).powi(2)).collect();
        let guess = mp.guess(s, vec![axi.force, c, r1, r2], |region, x| {
            if region == 0 {
                axi.bvp.eval(x)
            } else {
                let st = axi.state(x);
                let dpsi = st[4];
                vec![st[0], st[2], dpsi]
            }
        });
        self.finish(delta, rho_inf, guess)
    }

    /// The next state by continuation from `prev`, with the large-Δ scalings as predictor
    /// (F ∝ Δ, C ∝ Δ^{1/2}, L_O ∝ Δ^{1/2}, L_I ∝ Δ^{-1/2}, Z ∝ Δ).
    fn continue_from(
        &self,
        prev: &TensionFieldSolution,
        delta: f64,
    ) -> Result<TensionFieldSolution, TheoryError> {
        let ratio = delta / prev.delta;
        // Near the onset the scalings do not hold yet: interpolate the exponents.
        let w = ((prev.delta - 2.5) / 10.0).clamp(0.0, 1.0);
        let p = vec![
            prev.force * ratio,
            prev.c * ratio.powf(0.5 * w + (1.0 - w) * 0.8),
            prev.l_inner * ratio.powf(-0.5 * w),
            prev.l_outer * ratio.powf(0.5 * w + (1.0 - w) * 0.5),
        ];
        let rho_inf = p[LO] + self.outer_length;
        let mut g = Guess::from(&prev.bvp);
        g.x = prev.bvp.coarsened_mesh(self.tol);
        let t_old = prev.l_inner.powf(2.0 / 3.0);
        let t_new = p[LI].powf(2.0 / 3.0);
        let cs = p[C] / prev.c;
        let force_new = p[F];
        g = g.filled(|s| {
            let mut y = prev.bvp.eval(s);
            // Core: Z ∝ Δ and Ψ = t^{1/2} W ∝ C at the same s.
            if s > 0.0 {
                let [z, w, u] = core::physical(t_old * s, &y[..3], prev.force);
                let ws = cs * (t_old / t_new).sqrt();
                let c = core::unknowns(t_new * s, z * ratio, w * ws, u * ws, force_new);
                y[..3].copy_from_slice(&c);
            } else {
                y[0] *= ratio;
                y[2] = 0.0;
            }
            y[3] *= ratio;
            y[4] *= cs;
            y[5] *= cs;
            y
        });
        g.p = p;
        self.finish(delta, rho_inf, g)
    }

    /// The secant predictor at depth Δ from the last two solutions of a sweep: the state
    /// (in the stacked variable s of both regions, so that the free ends L_I and L_O move
    /// with it) and p = (F, C, L_I, L_O) extrapolated linearly in Δ through `prev` and
    /// `older`, on the mesh of `prev` coarsened where its residual allows. `None` when the
    /// step is more than twice the last one.
    fn secant_guess(
        &self,
        prev: &TensionFieldSolution,
        older: &TensionFieldSolution,
        delta: f64,
    ) -> Option<(f64, Guess)> {
        let r = (delta - prev.delta) / (prev.delta - older.delta);
        if !(r.is_finite() && r.abs() <= 2.0) {
            return None;
        }
        let p: Vec<f64> = prev
            .bvp
            .p
            .iter()
            .zip(&older.bvp.p)
            .map(|(a, b)| a + r * (a - b))
            .collect();
        if !(p[LI] > 0.0 && p[LO] > p[LI] && p[C] > 0.0) {
            return None;
        }
        let rho_inf = p[LO] + self.outer_length;
        let mut g = Guess::from(&prev.bvp);
        g.x = prev.bvp.coarsened_mesh(self.tol);
        g = g.filled(|s| {
            let a = prev.bvp.eval(s);
            let b = older.bvp.eval(s);
            a.iter().zip(&b).map(|(a, b)| a + r * (a - b)).collect()
        });
        g.p = p;
        Some((rho_inf, g))
    }

    /// Solve at depth Δ, from a previous solution (continuation) or from the onset.
    fn solve_at(
        &self,
        delta: f64,
        previous: Option<&TensionFieldSolution>,
        older: Option<&TensionFieldSolution>,
    ) -> Result<TensionFieldSolution, TheoryError> {
        Control::Depth(delta).check()?;
        crate::model::check_depth(delta, crate::model::MAX_DEPTH, "(Δ_c, 1e4]")?;
        check_poisson(self.nu)?;
        let dc = onset_depth()?;
        if delta <= dc {
            return Err(TheoryError::NotApplicable(format!(
                "the shell is not wrinkled at Δ = {delta}: the hoop stress of the axisymmetric shell stays tensile up to Δ_c = {dc:.6} (use `shellindent axisym` below the onset)"
            )));
        }
        if let Some(prev) = previous {
            let warm = self.march_from(prev, older, delta);
            if warm.is_ok() {
                return warm;
            }
        }
        // From just above the onset.
        let start = if delta < dc + 0.1 { delta } else { dc + 0.1 };
        let first = self.first_wrinkled_state(start)?;
        crate::continuation::march(
            first,
            delta,
            1.3,
            |s| s.delta,
            |s, d| self.continue_from(s, d),
        )
    }

    /// Continuation from `prev` to Δ in steps of at most a factor 1.3, each from the secant
    /// predictor through the last two states where there are two, else (or if Newton fails
    /// from it) from the scalings of [`Self::continue_from`].
    fn march_from(
        &self,
        prev: &TensionFieldSolution,
        older: Option<&TensionFieldSolution>,
        delta: f64,
    ) -> Result<TensionFieldSolution, TheoryError> {
        crate::continuation::march_secant(
            prev.clone(),
            older.cloned(),
            delta,
            1.3,
            |s| s.delta,
            |s, o, d| {
                if let Some((rho_inf, g)) = o.and_then(|o| self.secant_guess(s, o, d)) {
                    if let Ok(sol) = self.finish(d, rho_inf, g) {
                        return Ok(sol);
                    }
                }
                self.continue_from(s, d)
            },
        )
    }
}

impl Model for TensionField {
    type Solution = TensionFieldSolution;

    fn name(&self) -> String {
        "the tension-field shell (τ = ∞)".into()
    }

    fn tol(&self) -> f64 {
        self.tol
    }

    /// Solve at depth Δ > Δ_c (the force is not prescribable here: the model is solved at
    /// a depth only).
    fn solve(
        &self,
        control: Control,
        previous: Option<&TensionFieldSolution>,
    ) -> Result<TensionFieldSolution, TheoryError> {
        match control {
            Control::Depth(delta) => self.solve_at(delta, previous, None),
            Control::Force(f) => Err(TheoryError::NotApplicable(format!(
                "the tension-field model is solved at a prescribed depth, not at a force (F = {f})"
            ))),
        }
    }

    /// Continuation from `prev` with the secant predictor through `prev` and `older`
    /// ([`TensionField::secant_guess`]).
    fn solve_depth_after(
        &self,
        delta: f64,
        prev: &TensionFieldSolution,
        older: Option<&TensionFieldSolution>,
    ) -> Result<TensionFieldSolution, TheoryError> {
        self.solve_at(delta, Some(prev), older)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outer_jacobian_matches_differences() {
        let y = [-0.3, 1.7, 0.2];
        let (rho, force) = (2.3, 7.0);
        let mut dy = [0.0; 9];
        let mut df = [0.0; 3];
        outer_jacobian(rho, &y, force, &mut dy, &mut df);
        for c in 0..3 {
            let (mut yp, mut ym) = (y, y);
            yp[c] += 1e-6;
            ym[c] -= 1e-6;
            let (mut fp, mut fm) = ([0.0; 3], [0.0; 3]);
            outer_rhs(rho, &yp, force, &mut fp);
            outer_rhs(rho, &ym, force, &mut fm);
            for r in 0..3 {
                let fd = (fp[r] - fm[r]) / 2e-6;
                assert!((fd - dy[r * 3 + c]).abs() < 1e-6 * (1.0 + fd.abs()));
            }
        }
        let (mut fp, mut fm) = ([0.0; 3], [0.0; 3]);
        outer_rhs(rho, &y, force + 1e-6, &mut fp);
        outer_rhs(rho, &y, force - 1e-6, &mut fm);
        for r in 0..3 {
            assert!(((fp[r] - fm[r]) / 2e-6 - df[r]).abs() < 1e-6);
        }
    }
}
