//! The 95 % intervals and the identifiability measure of the estimator (the module doc of
//! [`super`]): the Student-t quantile, the profile likelihood and the smallest eigenvalue
//! of the scaled information matrix.

use super::{FitError, Problem};
use crate::levenberg_marquardt::{minimize, Options};

/// The two-sided 95 % Student-t quantile for `nu` degrees of freedom (Cornish–Fisher
/// expansion about the normal quantile, Abramowitz & Stegun 26.7.5; 1e-4 for ν ≥ 5).
pub fn student_t_975(nu: usize) -> f64 {
    let z: f64 = 1.959963984540054;
    let n = nu as f64;
    z + (z.powi(3) + z) / (4.0 * n)
        + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * n * n)
        + (3.0 * z.powi(7) + 19.0 * z.powi(5) + 17.0 * z.powi(3) - 15.0 * z) / (384.0 * n.powi(3))
        + (79.0 * z.powi(9) + 776.0 * z.powi(7) + 1482.0 * z.powi(5)
            - 1920.0 * z.powi(3)
            - 945.0 * z)
            / (92160.0 * n.powi(4))
}

/// The profile χ² with unknown `i` held at `xi`.
fn profile_chi2(
    pb: &Problem,
    x: &[f64],
    free: &[bool; 3],
    i: usize,
    xi: f64,
) -> Result<(f64, Vec<f64>), FitError> {
    let mut f = *free;
    f[i] = false;
    let mut xs = x.to_vec();
    xs[i] = xi;
    // A held value where the model is not defined (outside its tables) counts as excluded.
    match minimize(pb, &xs, &f, Options::default()) {
        Ok(rep) => Ok((rep.chi2, rep.x)),
        Err(_) => Ok((f64::INFINITY, xs)),
    }
}

/// The 95 % profile interval of unknown `i` (in x units): where the profile χ² reaches
/// `target`, bracketed outward in steps of the standard error `se`, then bisected.
/// None when a side does not close within ln(1000) (log unknowns).
pub(super) fn profile(
    pb: &Problem,
    x: &[f64],
    free: &[bool; 3],
    i: usize,
    target: f64,
    se: f64,
) -> Result<Option<(f64, f64)>, FitError> {
    let limit = if i < 2 {
        1000f64.ln()
    } else {
        1e3 * se.max(1e-12)
    };
    let mut ends = [0.0; 2];
    for (side, sign) in [-1.0f64, 1.0].iter().enumerate() {
        let mut inner = (x[i], x.to_vec());
        let mut step = 1.5 * se.max(1e-6);
        let mut outer = None;
        while step <= limit {
            let xi = x[i] + sign * step;
            match profile_chi2(pb, &inner.1, free, i, xi) {
                Ok((c, _)) if c >= target => {
                    outer = Some(xi);
                    break;
                }
                Ok((_, xs)) => inner = (xi, xs),
                Err(_) => {
                    outer = None;
                    break;
                }
            }
            step *= 1.6;
        }
        let Some(mut hi) = outer else { return Ok(None) };
        let mut lo = inner.0;
        let mut xs = inner.1;
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            let (c, xm) = profile_chi2(pb, &xs, free, i, mid)?;
            if c < target {
                lo = mid;
                xs = xm;
            } else {
                hi = mid;
            }
            if (hi - lo).abs() < 1e-3 * se.max(1e-12) {
                break;
            }
        }
        ends[side] = 0.5 * (lo + hi);
    }
    Ok(Some((ends[0], ends[1])))
}

/// The smallest eigenvalue of a symmetric k×k matrix (k ≤ 3), by cyclic Jacobi rotations.
pub(super) fn smallest_eigenvalue(a: &[f64], k: usize) -> f64 {
    let mut m = a.to_vec();
    for _ in 0..50 {
        for p in 0..k {
            for q in p + 1..k {
                let apq = m[p * k + q];
                if apq.abs() < 1e-300 {
                    continue;
                }
                let theta = (m[q * k + q] - m[p * k + p]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for r in 0..k {
                    let (arp, arq) = (m[r * k + p], m[r * k + q]);
                    m[r * k + p] = c * arp - s * arq;
                    m[r * k + q] = s * arp + c * arq;
                }
                for r in 0..k {
                    let (apr, aqr) = (m[p * k + r], m[q * k + r]);
                    m[p * k + r] = c * apr - s * aqr;
                    m[q * k + r] = s * apr + c * aqr;
                }
            }
        }
    }
    (0..k).map(|i| m[i * k + i]).fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn student_t_quantiles_match_the_tables() {
        // t_{0.975} for ν = 5, 10, 30, 120 (standard tables).
        for (nu, t) in [
            (5, 2.570582),
            (10, 2.228139),
            (30, 2.042272),
            (120, 1.979930),
        ] {
            assert!(
                (student_t_975(nu) - t).abs() < 2e-4 * t,
                "ν = {nu}: {}",
                student_t_975(nu)
            );
        }
    }

    #[test]
    fn smallest_eigenvalue_of_a_known_matrix() {
        // [[2, 1], [1, 2]] has eigenvalues 1 and 3.
        assert!((smallest_eigenvalue(&[2.0, 1.0, 1.0, 2.0], 2) - 1.0).abs() < 1e-12);
        let e = smallest_eigenvalue(&[4.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0, 1.0, 2.0], 3);
        // Characteristic polynomial roots: 3 − √3, 3, 3 + √3.
        assert!((e - (3.0 - 3f64.sqrt())).abs() < 1e-12, "{e}");
    }
}
