//! The estimator: weighted least squares of the measured force against the model
//! `f = p R (δ − δ₀) K(Δ; τ)` ([`crate::force_model`]) in the unknowns
//! `x = (ln p, ln Y, δ₀/δ_max)` (Y = E t), any of them held.
//!
//! - **Start** from the regime asymptotes: the slope of the deepest third of the curve is
//!   taken as the isometry stiffness 1.99 pR (main text eq. FTforcelaw), giving p; the
//!   deepest point's secant stiffness f/(pRδ), read on the τ-free curve K(Δ), gives its Δ and so
//!   Y = Δ pR²/δ (for a curve reaching the onset this is the onset relation δ_c ≈ 2.52 pR²/Y);
//!   then a fit with the τ-free model (membrane + tension field), then the full model.
//! - **Identifiability**: the smallest eigenvalue of the scaled information matrix
//!   `D^{-1/2} JᵀJ D^{-1/2}` (1 for orthogonal columns, 0 for a direction the data do not see),
//!   and the profile likelihood: a parameter whose 95 % profile interval does not close
//!   within a factor 10³ is reported as not identified, with the combination the data do fix.
//! - **Intervals** (95 %): the covariance `s² (JᵀJ)^{-1}` (±q σ in the log unknowns) and the
//!   profile likelihood `χ²_prof(x_i) ≤ χ²_min + q² s²`, with `s² = 1` and q = 1.96 when the
//!   uncertainties are given, else `s² = χ²/(n − k)` and q the Student-t quantile.

use crate::force_model::{ForceModel, Regime};
use crate::levenberg_marquardt::{cholesky_solve, minimize, Options, Residuals};
use crate::measured_curve::Curve;
use crate::shell_theory::TheoryFailure;

/// What is known and what is fitted.
#[derive(Debug, Clone)]
pub struct Setup {
    pub radius: f64,
    pub poisson: f64,
    /// Known thickness t: the model with bending at τ = pR²√(12(1−ν²))/(Y t); None: τ = ∞.
    pub thickness: Option<f64>,
    /// Free unknowns among p, Y, δ₀.
    pub fit_pressure: bool,
    pub fit_stretching: bool,
    pub fit_offset: bool,
    /// Held values (or starts) of p (Pa), Y (N/m), δ₀ (m).
    pub pressure: Option<f64>,
    pub stretching: Option<f64>,
    pub offset: f64,
}

/// An interval (lo, hi) in SI units, or why there is none.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Interval {
    pub lo: f64,
    pub hi: f64,
}

/// One fitted unknown.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Estimate {
    pub name: &'static str,
    pub unit: &'static str,
    pub value: f64,
    pub standard_error: f64,
    pub covariance_interval: Interval,
    pub profile_interval: Option<Interval>,
}

/// A fitted point.
#[derive(Debug, Clone, serde::Serialize)]
pub struct FittedPoint {
    pub depth: f64,
    pub force: f64,
    pub model: f64,
    pub residual: f64,
    /// Residual over the uncertainty (or over s).
    pub normalized_residual: f64,
    pub delta: f64,
    pub regime: &'static str,
}

/// The result of a fit.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Fit {
    pub pressure: f64,
    pub stretching: f64,
    pub young: Option<f64>,
    pub offset: f64,
    pub tau: Option<f64>,
    pub l_p: f64,
    pub estimates: Vec<Estimate>,
    pub chi2: f64,
    pub dof: usize,
    /// χ²/dof (meaningful when the uncertainties are given).
    pub reduced_chi2: f64,
    /// √(Σ residual²/dof) in N.
    pub residual_scatter: f64,
    pub sigma_given: bool,
    /// Correlation matrix of the free unknowns (covariance).
    pub correlation: Vec<Vec<f64>>,
    pub points: Vec<FittedPoint>,
    pub iterations: usize,
    pub evaluations: usize,
    pub interpolation_error: f64,
    pub onset_depth: f64,
    pub warnings: Vec<String>,
}

/// A fit that cannot give a number.
#[derive(Debug, Clone, thiserror::Error)]
pub enum FitError {
    #[error("{0}")]
    Input(String),
    #[error("not identifiable: {0}")]
    NotIdentifiable(String),
    #[error(transparent)]
    Theory(#[from] TheoryFailure),
    #[error("the fit did not converge: {0}")]
    NotConverged(String),
}

struct Problem<'a> {
    curve: &'a Curve,
    setup: &'a Setup,
    model: &'a ForceModel,
    /// Use the τ-free model even if t is known (the start).
    tau_free: bool,
    scale_offset: f64,
    sigma: Vec<f64>,
}

const STEM: [&str; 3] = ["pressure p", "stretching stiffness Et", "contact offset δ₀"];

impl Problem<'_> {
    fn tau_factor(&self) -> Option<f64> {
        if self.tau_free {
            return None;
        }
        self.setup.thickness.map(|t| {
            let nu = self.setup.poisson;
            self.setup.radius.powi(2) * (12.0 * (1.0 - nu * nu)).sqrt() / t
        })
    }

    /// Model force, its derivatives in x, Δ and the regime at point i.
    fn point(&self, x: &[f64], i: usize) -> Result<(f64, [f64; 3], f64, Regime), String> {
        let r = self.setup.radius;
        let (a, b) = (x[0], x[1]);
        let d0 = x[2] * self.scale_offset;
        let s = self.curve.depth[i] - d0;
        if s <= 0.0 {
            return Ok((0.0, [0.0; 3], 0.0, Regime::Linear));
        }
        let u = s.ln() + b - a - 2.0 * r.ln();
        if u > (10.0 * self.model.delta_max()).ln() {
            return Err(format!("Δ = {:.3e} beyond the tabulated model", u.exp()));
        }
        let v = self.tau_factor().map(|c| a - b + c.ln());
        let k = self.model.stiffness(u, v).map_err(|e| e.0)?;
        let m = a.exp() * r * s * k.y.exp();
        let d = [
            m * (1.0 - k.y_u + k.y_v),
            m * (k.y_u - k.y_v),
            -m * (1.0 + k.y_u) / s * self.scale_offset,
        ];
        Ok((m, d, u.exp(), k.regime))
    }
}

impl Residuals for Problem<'_> {
    fn n(&self) -> usize {
        self.curve.depth.len()
    }
    fn eval(&self, x: &[f64], r: &mut [f64], jac: &mut [f64]) -> Result<(), String> {
        for i in 0..self.n() {
            let (m, d, _, _) = self.point(x, i)?;
            let w = 1.0 / self.sigma[i];
            r[i] = (self.curve.force[i] - m) * w;
            for c in 0..3 {
                jac[i * 3 + c] = -d[c] * w;
            }
        }
        Ok(())
    }
}

mod intervals;
mod start;

/// The stiffness f/δ of the line through the origin that fits the curve best (N/m).
fn secant_line_stiffness(curve: &Curve) -> f64 {
    let n = curve.depth.len();
    (0..n).map(|i| curve.force[i] * curve.depth[i]).sum::<f64>()
        / curve.depth.iter().map(|d| d * d).sum::<f64>()
}

/// Whether the line f = k δ leaves no curvature for the model to see: with uncertainties, its
/// χ²/dof within three standard deviations of 1; without, every residual within 0.1 % of the
/// largest force (a tenth of the 1 % that defines [`Regime::Linear`]: a curve bent by more
/// goes to the search, which refuses it there if it ends wholly in the linear regime).
fn straight_line_explains(curve: &Curve) -> bool {
    let k = secant_line_stiffness(curve);
    let n = curve.depth.len();
    let res = |i: usize| curve.force[i] - k * curve.depth[i];
    match &curve.sigma {
        Some(s) => {
            let dof = (n - 1).max(1) as f64;
            let chi2: f64 = (0..n).map(|i| (res(i) / s[i]).powi(2)).sum();
            chi2 / dof <= 1.0 + 3.0 * (2.0 / dof).sqrt()
        }
        None => {
            let fmax = curve.force.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            (0..n).all(|i| res(i).abs() <= 1e-3 * fmax)
        }
    }
}

/// The refusal of a straight curve f = K δ (p and Et both free).
fn straight_line_refusal(curve: &Curve) -> FitError {
    let n = curve.depth.len();
    let k_si = secant_line_stiffness(curve);
    FitError::NotIdentifiable(format!(
        "the {n} points lie on a straight line f = K δ with K = {k_si:.6e} N/m (within 0.1 % of the largest force, or within the given uncertainties): such a curve fixes one combination of p and Et — k(τ) pR in the linear regime (shallow), 1.99 pR in the isometry regime (deep) — not both (hold one with --pressure or --stretching, or add points across the onset of wrinkling)"
    ))
}

/// The refusal of a curve wholly in the linear regime, f = k(τ) pR δ (p and Et both free).
fn linear_regime_refusal(curve: &Curve) -> FitError {
    let n = curve.depth.len();
    let k_si = secant_line_stiffness(curve);
    FitError::NotIdentifiable(format!(
        "all {n} points lie in the linear regime, where f = k(τ) pR δ: the data fix only the stiffness f/δ = {k_si:.6e} N/m, not p and Et separately (hold one with --pressure or --stretching, or indent deeper)"
    ))
}

pub use intervals::student_t_975;
use intervals::{profile, smallest_eigenvalue};
pub use start::check_input;
use start::start;

/// Fit `curve` with `model` under `setup`.
pub fn fit(curve: &Curve, setup: &Setup, model: &ForceModel) -> Result<Fit, FitError> {
    check_input(curve, setup)?;
    let n = curve.depth.len();
    let free = [setup.fit_pressure, setup.fit_stretching, setup.fit_offset];
    let kf = free.iter().filter(|&&f| f).count();
    // check_input: kf ≥ 1, n > kf and some force > 0.
    // A straight line through the origin fixes one stiffness K = f/δ and so one combination of
    // p and Et: k(τ) pR in the linear regime (main text eq. 1's small-Δ limit, f = k(τ) pR δ)
    // and 1.99 pR in the isometry regime (eq. FTforcelaw). Refuse it before the search roams
    // the valley of equal K to the edge of the model's τ range, tabulating every τ it passes.
    let linear_pair = setup.fit_pressure && setup.fit_stretching && setup.thickness.is_some();
    if setup.fit_pressure
        && setup.fit_stretching
        && !setup.fit_offset
        && straight_line_explains(curve)
    {
        return Err(straight_line_refusal(curve));
    }
    let fmax = curve.force.iter().fold(0.0f64, |m, v| m.max(*v));
    let sigma = curve.sigma.clone().unwrap_or_else(|| vec![fmax; n]);
    let scale_offset = curve.depth[n - 1].abs().max(1e-300);
    let x0s = start(curve, setup, model)?;
    let mut x = vec![x0s[0], x0s[1], setup.offset / scale_offset];
    let mut pb = Problem {
        curve,
        setup,
        model,
        tau_free: true,
        scale_offset,
        sigma,
    };
    let opts = Options::default();
    let coarse = minimize(&pb, &x, &free, opts).map_err(FitError::NotConverged)?;
    let (coarse_iterations, coarse_evaluations) = (coarse.iterations, coarse.evaluations);
    if coarse.x.iter().all(|v| v.is_finite()) {
        x = coarse.x;
    }
    pb.tau_free = false;
    if let Some(c) = pb.tau_factor() {
        // Start the model with bending inside its τ range: move the free one of ln p, ln Y
        // (the τ-free start knows nothing of τ).
        let (lo, hi) = (
            crate::force_model::TAU_MIN * 1.3,
            crate::force_model::TAU_MAX / 1.3,
        );
        let tau = (x[0] - x[1]).exp() * c;
        let t = if tau.is_finite() {
            tau.clamp(lo, hi)
        } else {
            lo
        };
        if t != tau {
            if free[1] || !free[0] {
                x[1] = x[0] + (c / t).ln();
            } else {
                x[0] = x[1] + (t / c).ln();
            }
        }
        model.prepare(t / 1.3, t * 1.3)?;
    }
    let all_linear_at =
        |x: &[f64]| (0..n).all(|i| matches!(pb.point(x, i), Ok((_, _, _, Regime::Linear))));
    let rep = minimize(&pb, &x, &free, opts).map_err(FitError::NotConverged)?;
    if !rep.converged && linear_pair && all_linear_at(&rep.x) {
        return Err(linear_regime_refusal(curve));
    }
    if !rep.converged {
        return Err(FitError::NotConverged(format!(
            "{} (χ² = {:.4e}, {} evaluations)",
            rep.message, rep.chi2, rep.evaluations
        )));
    }
    let x = rep.x.clone();
    let chi2 = rep.chi2;
    let dof = n - kf;
    let sigma_given = curve.sigma.is_some();
    let s2 = if sigma_given { 1.0 } else { chi2 / dof as f64 };
    let q = if sigma_given {
        1.959963984540054
    } else {
        student_t_975(dof)
    };
    // Information matrix over the free unknowns.
    let idx: Vec<usize> = (0..3).filter(|&i| free[i]).collect();
    let (mut r, mut jac) = (vec![0.0; n], vec![0.0; 3 * n]);
    pb.eval(&x, &mut r, &mut jac)
        .map_err(FitError::NotConverged)?;
    let mut a = vec![0.0; kf * kf];
    for row in 0..n {
        for (p, &ip) in idx.iter().enumerate() {
            for (qq, &iq) in idx.iter().enumerate() {
                a[p * kf + qq] += jac[row * 3 + ip] * jac[row * 3 + iq];
            }
        }
    }
    let diag: Vec<f64> = (0..kf).map(|p| a[p * kf + p]).collect();
    let scaled: Vec<f64> = (0..kf * kf)
        .map(|e| a[e] / (diag[e / kf] * diag[e % kf]).sqrt())
        .collect();
    let lam_min = smallest_eigenvalue(&scaled, kf);
    let regimes: Vec<Regime> = (0..n)
        .map(|i| pb.point(&x, i).map(|p| p.3))
        .collect::<Result<_, _>>()
        .map_err(|e| FitError::Theory(TheoryFailure(e)))?;
    let all_linear = regimes.iter().all(|r| *r == Regime::Linear);
    if (setup.fit_pressure && setup.fit_stretching && all_linear && setup.thickness.is_some())
        || lam_min.is_nan()
        || lam_min <= 1e-9
    {
        if all_linear {
            return Err(linear_regime_refusal(curve));
        }
        return Err(FitError::NotIdentifiable(format!(
            "the data do not separate the unknowns (smallest eigenvalue of the scaled information matrix {lam_min:.2e}); hold one of them"
        )));
    }
    // Covariance.
    let mut cov = vec![0.0; kf * kf];
    for c in 0..kf {
        let mut e = vec![0.0; kf];
        e[c] = 1.0;
        let col = cholesky_solve(&a, &e, kf).ok_or_else(|| {
            FitError::NotIdentifiable("the information matrix is singular".into())
        })?;
        for rr in 0..kf {
            cov[rr * kf + c] = col[rr] * s2;
        }
    }
    let mut estimates = vec![];
    let mut warnings = vec![];
    for (p, &ip) in idx.iter().enumerate() {
        let se = cov[p * kf + p].sqrt();
        let to_si = |v: f64| if ip < 2 { v.exp() } else { v * scale_offset };
        let prof = profile(&pb, &x, &free, ip, chi2 + q * q * s2, se)?;
        let profile_interval = match prof {
            Some((lo, hi)) => Some(Interval {
                lo: to_si(lo),
                hi: to_si(hi),
            }),
            None => {
                if ip < 2 && kf > 1 {
                    return Err(FitError::NotIdentifiable(format!(
                        "the profile likelihood of the {} stays within the 95 % level over a factor 1000: the data do not determine it (hold another unknown, or add deeper points)",
                        STEM[ip]
                    )));
                }
                warnings.push(format!(
                    "the profile interval of the {} does not close",
                    STEM[ip]
                ));
                None
            }
        };
        estimates.push(Estimate {
            name: ["pressure", "stretching", "offset"][ip],
            unit: ["Pa", "N/m", "m"][ip],
            value: to_si(x[ip]),
            standard_error: if ip < 2 {
                se * x[ip].exp()
            } else {
                se * scale_offset
            },
            covariance_interval: Interval {
                lo: to_si(x[ip] - q * se),
                hi: to_si(x[ip] + q * se),
            },
            profile_interval,
        });
    }
    let correlation = (0..kf)
        .map(|i| {
            (0..kf)
                .map(|j| cov[i * kf + j] / (cov[i * kf + i] * cov[j * kf + j]).sqrt())
                .collect()
        })
        .collect();
    let s = s2.sqrt();
    let points: Vec<FittedPoint> = (0..n)
        .map(|i| {
            let (m, _, delta, regime) = pb.point(&x, i).map_err(TheoryFailure)?;
            let res = curve.force[i] - m;
            Ok(FittedPoint {
                depth: curve.depth[i],
                force: curve.force[i],
                model: m,
                residual: res,
                normalized_residual: res / (pb.sigma[i] * s),
                delta,
                regime: regime.name(),
            })
        })
        .collect::<Result<_, TheoryFailure>>()?;
    let (p, y) = (x[0].exp(), x[1].exp());
    let r_ = setup.radius;
    let l_p = (p * r_.powi(3) / y).sqrt();
    let tau = pb.tau_factor().map(|c| c * p / y);
    let dmax = points.iter().fold(0.0f64, |m, q| m.max(q.delta));
    let dmin = points
        .iter()
        .filter(|q| q.delta > 0.0)
        .fold(f64::INFINITY, |m, q| m.min(q.delta));
    if dmin > model.delta_max() {
        return Err(FitError::Input(format!(
            "every point lies deeper than Δ = {:.0} (the shallowest at Δ = {dmin:.4e}): beyond the tabulated shallow-shell theory",
            model.delta_max()
        )));
    }
    if dmax > model.delta_max() {
        warnings.push(format!(
            "points beyond Δ = {:.0} use the extrapolated isometry branch",
            model.delta_max()
        ));
    }
    if tau.is_none() && dmin < model.membrane_delta_min() {
        warnings.push(format!(
            "points at Δ < {} are below the tabulated membrane model (give --thickness for the model with bending)",
            model.membrane_delta_min()
        ));
    }
    let deepest = curve.depth[n - 1] - x[2] * scale_offset;
    if deepest > 0.1 * r_ {
        warnings.push(format!(
            "depths up to {deepest:.4e} m are not ≪ R = {r_} m: the shallow-shell equations assume δ ≪ R"
        ));
    }
    Ok(Fit {
        pressure: p,
        stretching: y,
        young: setup.thickness.map(|t| y / t),
        offset: x[2] * scale_offset,
        tau,
        l_p,
        estimates,
        chi2,
        dof,
        reduced_chi2: chi2 / dof as f64,
        residual_scatter: (points.iter().map(|q| q.residual * q.residual).sum::<f64>()
            / dof as f64)
            .sqrt(),
        sigma_given,
        correlation,
        points,
        iterations: coarse_iterations + rep.iterations,
        evaluations: coarse_evaluations + rep.evaluations,
        interpolation_error: model.interpolation_error(),
        onset_depth: model.delta_j() * l_p * l_p / r_,
        warnings,
    })
}
