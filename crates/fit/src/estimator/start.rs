//! The checks on the input and the start of the estimator from the regime asymptotes
//! (the module doc of [`super`]).

use super::{FitError, Setup};
use crate::force_model::ForceModel;
use crate::measured_curve::Curve;
use crate::shell_theory::{self, TheoryFailure};

/// Invert the τ-free K(Δ) (increasing) for Δ by bisection in ln Δ.
fn tau_free_delta(model: &ForceModel, k: f64) -> Result<f64, TheoryFailure> {
    let (mut lo, mut hi) = (model.membrane_delta_min().ln(), model.delta_max().ln());
    let kl = model.stiffness(lo, None)?.y.exp();
    let kh = model.stiffness(hi, None)?.y.exp();
    if k <= kl {
        return Ok(lo.exp());
    }
    if k >= kh {
        return Ok(hi.exp());
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if model.stiffness(mid, None)?.y.exp() < k {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((0.5 * (lo + hi)).exp())
}

/// The start from the regime asymptotes (module doc).
pub(super) fn start(
    curve: &Curve,
    setup: &Setup,
    model: &ForceModel,
) -> Result<[f64; 2], FitError> {
    let n = curve.depth.len();
    let r = setup.radius;
    let p0 = match setup.pressure {
        Some(p) if !setup.fit_pressure || setup.stretching.is_none() => p,
        _ => {
            let lo = (2 * n) / 3;
            let (xs, ys) = (&curve.depth[lo.min(n - 2)..], &curve.force[lo.min(n - 2)..]);
            let m = xs.len() as f64;
            let (mx, my) = (xs.iter().sum::<f64>() / m, ys.iter().sum::<f64>() / m);
            let sxy: f64 = xs.iter().zip(ys).map(|(x, y)| (x - mx) * (y - my)).sum();
            let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
            let slope = sxy / sxx;
            let p = slope / (shell_theory::isometry_stiffness() * r);
            if setup.pressure.is_some() && !setup.fit_pressure {
                setup.pressure.unwrap_or(p)
            } else if p.is_finite() && p > 0.0 {
                p
            } else {
                return Err(FitError::Input(
                    "the deep part of the curve does not rise: no start for p".into(),
                ));
            }
        }
    };
    let y0 = match setup.stretching {
        Some(y) if !setup.fit_stretching => y,
        _ => {
            let last = n - 1;
            let s = curve.depth[last] - setup.offset;
            let k = curve.force[last] / (p0 * r * s);
            let delta = tau_free_delta(model, k)?;
            setup.stretching.unwrap_or(delta * p0 * r * r / s)
        }
    };
    Ok([p0.ln(), y0.ln()])
}

/// The checks that need no model: enough points, some force, depths the shallow-shell
/// equations hold at (δ − δ₀ < 0.2 R for at least one point: they assume δ ≪ R).
pub fn check_input(curve: &Curve, setup: &Setup) -> Result<(), FitError> {
    let n = curve.depth.len();
    let kf = [setup.fit_pressure, setup.fit_stretching, setup.fit_offset]
        .iter()
        .filter(|&&f| f)
        .count();
    if kf == 0 {
        return Err(FitError::Input(
            "nothing to fit: --fit names no unknown".into(),
        ));
    }
    if n <= kf {
        return Err(FitError::Input(format!(
            "{n} points cannot determine {kf} unknowns: at least {} points are needed",
            kf + 1
        )));
    }
    if curve.force.iter().all(|&f| f <= 0.0) {
        return Err(FitError::Input(
            "every force is zero: nothing to fit".into(),
        ));
    }
    let r = setup.radius;
    let shallowest = curve
        .depth
        .iter()
        .map(|d| d - setup.offset)
        .filter(|&s| s > 0.0)
        .fold(f64::INFINITY, f64::min);
    if shallowest.is_nan() || shallowest >= 0.2 * r {
        return Err(FitError::Input(format!(
            "every depth lies outside the shallow-shell theory (the shallowest, {shallowest:.4e} m, is not ≪ R = {r} m; it needs δ < 0.2 R)"
        )));
    }
    Ok(())
}
