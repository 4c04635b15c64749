//! The force curve of a shell across its regimes: which model holds at a depth, the checks
//! of the theory's validity, and the stitching of the models into one curve F(Δ).
//!
//! # Regimes
//!
//! - [`Regime::Linear`]: F within 1 % of the linear stiffness with bending,
//!   `F = k(τ)Δ` ([`crate::bending::linear_stiffness`]);
//! - [`Regime::Axisymmetric`]: below the onset of wrinkling, the shell with bending
//!   ([`crate::bending`]);
//! - [`Regime::Wrinkled`]: above the onset, the tension field ([`crate::tension_field`], main
//!   text section "Tension field theory description of wrinkling");
//! - [`Regime::Isometry`]: wrinkled, with F within 1 % of the wrinkly isometry's
//!   `F = 1.99Δ` (main text eq. (12) [FTforcelaw]; [`crate::asymptotics`]).
//!
//! # The onset and the models
//!
//! The shell may wrinkle where the hoop stress of the axisymmetric shell with bending first
//! turns compressive, Δ_c(τ) ([`crate::onset`], [`OnsetCriterion::HoopStress`]). With bending
//! the shell needs some compression before a mode cos mθ pays for its bending: the
//! linear-stability onset (issue 12) lies above it, and is given to the curve by
//! [`CurveSolver::with_onset`] ([`OnsetCriterion::LinearStability`]); the curve uses the
//! onset it holds and says which ([`ForceCurve::onset`]).
//!
//! Tension-field theory (τ = ∞) has its own onset, the membrane Δ_c = 2.5196
//! ([`crate::tension_field::onset_depth`]). A depth is solved by the tension field when it
//! lies above both onsets, and by the shell with bending otherwise; a depth past the
//! wrinkling onset but below the membrane's (possible when bending moves the onset down) is
//! [`Regime::Wrinkled`] solved by the shell with bending, labelled `"wrinkled (onset)"`.
//! Each model continues from its own last solution, so the curve is the two models' sweeps
//! ([`crate::continuation::sweep_from`]) merged in the order of the depths.

use crate::asymptotics::Constants;
use crate::bending::{linear_stiffness, BendingShell};
use crate::continuation::sweep_from;
use crate::energies::energies;
use crate::model::ModelSolution;
use crate::tension_field::{onset_depth, TensionField};
use crate::{Scales, TheoryError};

/// The regime of the shell at a depth.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Regime {
    Linear,
    Axisymmetric,
    Wrinkled,
    Isometry,
}

impl Regime {
    /// Its name in tables, CSV and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Regime::Linear => "linear",
            Regime::Axisymmetric => "axisymmetric",
            Regime::Wrinkled => "wrinkled",
            Regime::Isometry => "isometry",
        }
    }
    /// Past the onset of wrinkling.
    pub fn is_wrinkled(self) -> bool {
        matches!(self, Regime::Wrinkled | Regime::Isometry)
    }
}

/// The model that solved a point of the curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CurveModel {
    /// The axisymmetric shell with bending.
    Bending,
    /// The tension field (τ = ∞).
    TensionField,
}

/// How the onset of wrinkling was decided.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OnsetCriterion {
    /// Where the hoop stress of the axisymmetric shell with bending first vanishes.
    HoopStress,
    /// Where a mode cos mθ of the axisymmetric state first becomes unstable (issue 12).
    LinearStability { m: u32 },
}

/// The onset of wrinkling used for the regimes.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct WrinklingOnset {
    /// Δ_c.
    pub delta_c: f64,
    /// F at Δ_c (of the axisymmetric shell with bending).
    pub force_c: f64,
    /// ρ_c, where the first compression or the unstable mode sits.
    pub rho_c: f64,
    pub criterion: OnsetCriterion,
}

/// One point of the force curve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CurvePoint {
    /// Δ.
    pub delta: f64,
    /// F.
    pub force: f64,
    pub regime: Regime,
    pub model: CurveModel,
    /// The wrinkled annulus `[L_I, L_O]` (tension field only).
    pub l_inner: Option<f64>,
    pub l_outer: Option<f64>,
    /// The wrinkle number m* of the sub-dominant energies (tension field only).
    pub wrinkle_number: Option<f64>,
}

impl CurvePoint {
    /// The regime's name, `"wrinkled (onset)"` for a wrinkled depth solved by the shell
    /// with bending (past the wrinkling onset, below the membrane's).
    pub fn label(&self) -> &'static str {
        match (self.regime, self.model) {
            (Regime::Wrinkled, CurveModel::Bending) => "wrinkled (onset)",
            (r, _) => r.name(),
        }
    }
}

/// A force curve: the points, the onset it used and the warnings on the theory's validity.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ForceCurve {
    pub tau: f64,
    pub nu: f64,
    /// k(τ) = lim F/Δ as Δ → 0.
    pub linear_stiffness: f64,
    /// lim F/Δ as Δ → ∞, 1.99 (main text eq. (12) [FTforcelaw]).
    pub wrinkled_stiffness: f64,
    /// The onset of wrinkling used for the regimes.
    pub onset: WrinklingOnset,
    /// Δ_c of the membrane (τ = ∞), above which the tension field is solved.
    pub membrane_onset: f64,
    pub warnings: Vec<String>,
    pub points: Vec<CurvePoint>,
}

/// The models of a force curve at (τ, ν), and the onset.
#[derive(Debug, Clone)]
pub struct CurveSolver {
    tau: f64,
    nu: f64,
    bending: BendingShell,
    tension_field: TensionField,
    onset: WrinklingOnset,
    membrane_onset: f64,
    constants: Constants,
}

impl CurveSolver {
    /// The models at (τ, ν) (solver tolerance 1e-6) and the hoop-stress onset of the shell
    /// with bending (solved to 1e-8, Δ_c to 1e-10).
    pub fn new(tau: f64, nu: f64) -> Result<Self, TheoryError> {
        let bending = BendingShell::new(tau, nu)?;
        let o = bending.clone().with_tol(1e-8)?.onset(1e-10)?;
        Ok(CurveSolver {
            tau,
            nu,
            bending,
            tension_field: TensionField {
                nu,
                ..TensionField::default()
            },
            onset: WrinklingOnset {
                delta_c: o.delta_c,
                force_c: o.force_c,
                rho_c: o.rho_c,
                criterion: OnsetCriterion::HoopStress,
            },
            membrane_onset: onset_depth()?,
            constants: Constants::compute(),
        })
    }

    /// The same models solved to the relative tolerance `tol` ∈ [1e-12, 1e-2] (the onset
    /// keeps its own, 1e-8).
    pub fn with_tol(mut self, tol: f64) -> Result<Self, TheoryError> {
        self.bending = self.bending.with_tol(tol)?;
        self.tension_field.tol = tol;
        Ok(self)
    }

    /// Use another onset of wrinkling for the regimes (the hook for the linear-stability
    /// onset of issue 12, which lies above the hoop-stress one).
    pub fn with_onset(mut self, onset: WrinklingOnset) -> Self {
        self.onset = onset;
        self
    }

    /// The onset used.
    pub fn onset(&self) -> WrinklingOnset {
        self.onset
    }

    /// The model that solves depth Δ.
    pub fn model_at(&self, delta: f64) -> CurveModel {
        if delta > self.onset.delta_c && delta > self.membrane_onset {
            CurveModel::TensionField
        } else {
            CurveModel::Bending
        }
    }

    /// The regime of a solved point.
    fn regime(&self, delta: f64, force: f64, model: CurveModel) -> Regime {
        match model {
            CurveModel::TensionField => {
                if (force / (self.constants.stiffness * delta) - 1.0).abs() < 0.01 {
                    Regime::Isometry
                } else {
                    Regime::Wrinkled
                }
            }
            CurveModel::Bending => {
                if (force / (linear_stiffness(self.tau) * delta) - 1.0).abs() < 0.01 {
                    Regime::Linear
                } else if delta > self.onset.delta_c {
                    Regime::Wrinkled
                } else {
                    Regime::Axisymmetric
                }
            }
        }
    }

    /// The warnings on the theory's validity for depths up to `delta_max`: τ not ≫ 1
    /// (tension-field theory is τ = ∞), Δ not ≪ exp(τ²) (main text eq. (20) [Inequalities-regime]:
    /// the wrinkle energy is negligible only there).
    pub fn warnings(&self, delta_max: f64) -> Vec<String> {
        let tau = self.tau;
        let mut w = vec![];
        if tau < 10.0 {
            w.push(format!(
                "τ = {tau:.3} is not ≫ 1: bending matters, and tension-field theory (τ = ∞) is only indicative"
            ));
        }
        if tau * tau < 700.0 && delta_max > 0.01 * (tau * tau).exp() {
            w.push(format!(
                "Δ up to {delta_max:.3e} is not ≪ exp(τ²) = {:.3e}: the wrinkle energy is not negligible (main text eq. (20), 1 ≪ Δ ≪ exp(τ²))",
                (tau * tau).exp()
            ));
        }
        w
    }

    /// The force curve at the depths `deltas`, calling `observe(done)` after each solved
    /// point. The first depth that a model cannot solve ends the curve with its error
    /// ([`crate::continuation`]'s policy).
    pub fn solve(
        &self,
        deltas: &[f64],
        mut observe: impl FnMut(usize),
    ) -> Result<ForceCurve, TheoryError> {
        let models: Vec<CurveModel> = deltas.iter().map(|&d| self.model_at(d)).collect();
        let pick = |m: CurveModel| -> Vec<f64> {
            deltas
                .iter()
                .zip(&models)
                .filter(|(_, &k)| k == m)
                .map(|(&d, _)| d)
                .collect()
        };
        let mut done = 0;
        let bending = sweep_from(&self.bending, &pick(CurveModel::Bending), None, |_, _| {
            done += 1;
            observe(done)
        })
        .into_result()?;
        let wrinkled = sweep_from(
            &self.tension_field,
            &pick(CurveModel::TensionField),
            None,
            |_, _| {
                done += 1;
                observe(done)
            },
        )
        .into_result()?;
        let (mut b, mut w) = (bending.iter(), wrinkled.iter());
        let mut points = Vec::with_capacity(deltas.len());
        for (&d, &m) in deltas.iter().zip(&models) {
            let p = match m {
                CurveModel::Bending => {
                    let s = b.next().expect("one bending solution per depth");
                    CurvePoint {
                        delta: d,
                        force: s.force(),
                        regime: self.regime(d, s.force(), m),
                        model: m,
                        l_inner: None,
                        l_outer: None,
                        wrinkle_number: None,
                    }
                }
                CurveModel::TensionField => {
                    let s = w.next().expect("one tension-field solution per depth");
                    let e = energies(s, self.tau, self.nu)?;
                    CurvePoint {
                        delta: d,
                        force: s.force(),
                        regime: self.regime(d, s.force(), m),
                        model: m,
                        l_inner: Some(s.l_inner),
                        l_outer: Some(s.l_outer),
                        wrinkle_number: Some(e.wrinkle_number),
                    }
                }
            };
            points.push(p);
        }
        let delta_max = deltas.iter().copied().fold(0.0, f64::max);
        Ok(ForceCurve {
            tau: self.tau,
            nu: self.nu,
            linear_stiffness: linear_stiffness(self.tau),
            wrinkled_stiffness: self.constants.stiffness,
            onset: self.onset,
            membrane_onset: self.membrane_onset,
            warnings: self.warnings(delta_max),
            points,
        })
    }
}

/// The force curve of a physical shell at the depths `depths` (in metres), with the
/// warnings of [`CurveSolver::warnings`] and the shallow-shell check δ ≪ R.
pub fn force_curve(
    scales: &Scales,
    depths: &[f64],
    observe: impl FnMut(usize),
) -> Result<ForceCurve, TheoryError> {
    force_curve_to(scales, depths, 1e-6, observe)
}

/// As [`force_curve_to`], with the onset of wrinkling from the linear stability of the
/// shell with bending ([`crate::stability::onset`], Δ_c and m_c) when `linear_stability`
/// is set and that onset lies above the hoop-stress one (it does for every τ computed: a
/// mode needs some compression); [`ForceCurve::onset`] says which was used.
pub fn force_curve_with_onset_to(
    scales: &Scales,
    depths: &[f64],
    tol: f64,
    linear_stability: bool,
    observe: impl FnMut(usize),
) -> Result<ForceCurve, TheoryError> {
    let mut solver = CurveSolver::new(scales.tau, scales.shell.poisson)?.with_tol(tol)?;
    if linear_stability {
        let on = crate::stability::onset(scales.tau)?.wrinkling_onset();
        if on.delta_c > solver.onset().delta_c {
            solver = solver.with_onset(on);
        }
    }
    solve_scaled(&solver, scales, depths, observe)
}

/// [`force_curve`] with the models solved to the relative tolerance `tol` ∈ [1e-12, 1e-2].
pub fn force_curve_to(
    scales: &Scales,
    depths: &[f64],
    tol: f64,
    observe: impl FnMut(usize),
) -> Result<ForceCurve, TheoryError> {
    let solver = CurveSolver::new(scales.tau, scales.shell.poisson)?.with_tol(tol)?;
    solve_scaled(&solver, scales, depths, observe)
}

/// The curve of `solver` at the SI depths, with the warnings.
fn solve_scaled(
    solver: &CurveSolver,
    scales: &Scales,
    depths: &[f64],
    observe: impl FnMut(usize),
) -> Result<ForceCurve, TheoryError> {
    let deltas: Vec<f64> = depths
        .iter()
        .map(|&d| scales.depth_to_dimensionless(d))
        .collect();
    let mut curve = solver.solve(&deltas, observe)?;
    // The warnings are about the last depth asked for, as given.
    let last = depths.last().copied().unwrap_or(0.0);
    curve.warnings = solver.warnings(deltas.last().copied().unwrap_or(0.0));
    if last > 0.1 * scales.shell.radius {
        curve.warnings.push(format!(
            "depths up to {last} m are not ≪ R = {} m: the shallow-shell equations assume δ ≪ R",
            scales.shell.radius
        ));
    }
    Ok(curve)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At the paper's τ the regimes follow each other as the depth grows: linear at
    /// Δ = 0.01, axisymmetric below the onset, wrinkled above, the isometry far above
    /// (F/Δ within 1 % of 1.99 needs Δ ≳ 10³: tests/tension_field.rs).
    #[test]
    fn regimes_follow_each_other() {
        let solver = CurveSolver::new(52.5, 0.3).expect("valid");
        let dc = solver.onset().delta_c;
        assert!(dc > 2.0 && dc < 2.52, "Δ_c(52.5) = {dc}");
        let c = solver
            .solve(&[0.01, 1.5, 4.0, 3000.0], |_| {})
            .expect("solves");
        let regimes: Vec<Regime> = c.points.iter().map(|p| p.regime).collect();
        assert_eq!(
            regimes,
            [
                Regime::Linear,
                Regime::Axisymmetric,
                Regime::Wrinkled,
                Regime::Isometry
            ]
        );
        assert!(c.points[2].l_inner.is_some() && c.points[1].l_inner.is_none());
        assert_eq!(c.points[1].label(), "axisymmetric");
        assert!(c.warnings.is_empty(), "{:?}", c.warnings);
    }
}
