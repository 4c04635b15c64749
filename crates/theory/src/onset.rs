//! The onset of wrinkling in the axisymmetric membrane shell (main text: "Above a critical
//! value, Δ > Δ_c ≈ 2.52, the hoop stress becomes compressive, beginning a distance
//! r_c ≈ 0.58 ℓ_p from the indenter"; Vella et al. 2011).
//!
//! `h(Δ) = min_ρ σ_θθ(ρ; Δ)` decreases through zero at Δ_c; Brent's method finds the root
//! and ρ_c is where the minimum sits there. Beyond Δ_c the compressive annulus
//! `[ρ₁, ρ₂]` is bracketed around the minimum and its ends found by bisection on the
//! interpolant.

use crate::membrane::{MembraneShell, MembraneSolution};
use crate::TheoryError;

/// Where the hoop stress of the axisymmetric membrane shell first vanishes.
#[derive(Debug, Clone)]
pub struct Onset {
    /// Δ_c.
    pub delta_c: f64,
    /// ρ_c = r_c/ℓ_p.
    pub rho_c: f64,
    /// F at Δ_c.
    pub force_c: f64,
    /// The solution at Δ_c.
    pub solution: MembraneSolution,
    /// Solves spent by the root finder.
    pub evaluations: usize,
}

/// Brent's root finder on `[a, b]` with `f(a) f(b) < 0`, to absolute tolerance `xtol`.
pub(crate) fn brent(
    mut f: impl FnMut(f64) -> Result<f64, TheoryError>,
    mut a: f64,
    mut b: f64,
    xtol: f64,
) -> Result<f64, TheoryError> {
    let mut fa = f(a)?;
    let mut fb = f(b)?;
    if fa * fb > 0.0 {
        return Err(TheoryError::NotApplicable(format!(
            "no sign change on [{a}, {b}]: f = {fa}, {fb}"
        )));
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if fb * fc > 0.0 {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b)?;
    }
    Ok(b)
}

impl MembraneShell {
    /// Δ_c, ρ_c and F_c, with Δ found to `xtol` (default use: 1e-9).
    pub fn onset(&self, xtol: f64) -> Result<Onset, TheoryError> {
        let mut last = self.solve_depth(2.0, None)?;
        let mut evaluations = 1;
        let hoop_min = |d: f64,
                        last: &mut MembraneSolution,
                        evaluations: &mut usize|
         -> Result<f64, TheoryError> {
            let s = self.solve_depth(d, Some(last))?;
            *evaluations += 1;
            let h = s.hoop_minimum().0;
            *last = s;
            Ok(h)
        };
        // Bracket: the paper's 2.52 lies inside [2.2, 2.9].
        let delta_c = brent(|d| hoop_min(d, &mut last, &mut evaluations), 2.2, 2.9, xtol)?;
        let solution = self.solve_depth(delta_c, Some(&last))?;
        let (_, rho_c) = solution.hoop_minimum();
        Ok(Onset {
            delta_c,
            rho_c,
            force_c: solution.force,
            solution,
            evaluations: evaluations + 1,
        })
    }
}

impl MembraneSolution {
    /// The annulus `[ρ₁, ρ₂]` where σ_θθ < 0, or `None` below the onset.
    pub fn compressive_zone(&self) -> Option<(f64, f64)> {
        let (hmin, rmin) = self.hoop_minimum();
        if hmin >= 0.0 {
            return None;
        }
        let h = |r: f64| self.hoop(r);
        // σ_θθ → +∞ at the indenter and → 1/2 far away: step out from the minimum.
        let mut lo = rmin;
        while h(lo) < 0.0 {
            lo *= 0.5;
        }
        let mut hi = rmin;
        while h(hi) < 0.0 {
            hi = hi * 1.5 + 0.1;
            if hi > self.rho_inf {
                return None;
            }
        }
        let bisect = |mut pos: f64, mut neg: f64| {
            for _ in 0..200 {
                let mid = 0.5 * (pos + neg);
                if h(mid) < 0.0 {
                    neg = mid;
                } else {
                    pos = mid;
                }
                if (pos - neg).abs() < 1e-14 * (1.0 + mid) {
                    break;
                }
            }
            0.5 * (pos + neg)
        };
        Some((bisect(lo, rmin), bisect(hi, rmin)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_a_cubic_root() {
        let r = brent(|x| Ok(x * x * x - 2.0), 0.0, 2.0, 1e-14).expect("bracketed");
        assert!((r - 2f64.cbrt()).abs() < 1e-13);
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
}
