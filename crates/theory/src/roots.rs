//! The one bracketing root finder of the theory: Brent's method (R. P. Brent, *Algorithms for
//! Minimization without Derivatives*, 1973, ch. 4, procedure `zero`), which combines inverse
//! quadratic interpolation and the secant step with bisection, so that it never does worse
//! than bisection on a sign change; and golden-section search for the minimum of a unimodal
//! function (the hoop-stress minimum).
//!
//! The function may fail (each evaluation of the onset search is a boundary-value solve):
//! its error comes back as [`RootError::Evaluation`].

/// Why no root came back.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RootError<E> {
    #[error("no sign change on [{a}, {b}]: f = {fa}, {fb}")]
    NoSignChange { a: f64, b: f64, fa: f64, fb: f64 },
    #[error("no convergence after {iterations} iterations: x = {x}, f = {fx}")]
    MaxIterations { iterations: usize, x: f64, fx: f64 },
    #[error("{0}")]
    Evaluation(E),
}

/// A root and what it cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    pub x: f64,
    pub fx: f64,
    /// Evaluations of f, the two at the ends of the bracket included.
    pub evaluations: usize,
}

/// Brent's method on `[a, b]` with `f(a) f(b) ≤ 0`: stops when the bracket is shorter than
/// `2(2ε|x| + xtol/2)` or f vanishes, and fails after `max_iter` iterations.
pub fn brent<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    a: f64,
    b: f64,
    xtol: f64,
    max_iter: usize,
) -> Result<Root, RootError<E>> {
    let fa = f(a).map_err(RootError::Evaluation)?;
    let fb = f(b).map_err(RootError::Evaluation)?;
    brent_bracketed(f, (a, fa), (b, fb), xtol, max_iter).map(|r| Root {
        evaluations: r.evaluations + 2,
        ..r
    })
}

/// [`brent`] from a bracket whose ends are already evaluated: `(a, f(a))`, `(b, f(b))`
/// (the evaluations counted are the new ones).
pub fn brent_bracketed<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    (mut a, mut fa): (f64, f64),
    (mut b, mut fb): (f64, f64),
    xtol: f64,
    max_iter: usize,
) -> Result<Root, RootError<E>> {
    if fa * fb > 0.0 {
        return Err(RootError::NoSignChange { a, b, fa, fb });
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for evaluations in 0..max_iter {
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
            return Ok(Root {
                x: b,
                fx: fb,
                evaluations,
            });
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            // Inverse quadratic interpolation (or the secant step when a = c).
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
        fb = f(b).map_err(RootError::Evaluation)?;
    }
    Err(RootError::MaxIterations {
        iterations: max_iter,
        x: b,
        fx: fb,
    })
}

/// [`brent`] for a function that cannot fail.
pub fn brent_infallible(
    f: impl Fn(f64) -> f64,
    a: f64,
    b: f64,
    xtol: f64,
    max_iter: usize,
) -> Result<Root, RootError<std::convert::Infallible>> {
    brent(|x| Ok(f(x)), a, b, xtol, max_iter)
}

/// Golden-section search for the minimum of a unimodal `f` on `[a, b]`, to a bracket of
/// relative width 1e-13: `(x_min, f(x_min))`.
pub fn golden_minimum(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> (f64, f64) {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..200 {
        if (b - a).abs() < 1e-13 * (1.0 + a.abs()) {
            break;
        }
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    let x = 0.5 * (a + b);
    (x, f(x))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_cubic_root_superlinearly() {
        let r = brent_infallible(|x| x * x * x - 2.0, 0.0, 2.0, 1e-14, 100).expect("bracketed");
        assert!((r.x - 2f64.cbrt()).abs() < 1e-13);
        // Bisection would need ~47 evaluations for this bracket and tolerance.
        assert!(r.evaluations < 20, "{} evaluations", r.evaluations);
    }

    #[test]
    fn failures_are_typed() {
        assert!(matches!(
            brent_infallible(|x| x * x + 1.0, -1.0, 1.0, 1e-12, 100),
            Err(RootError::NoSignChange { .. })
        ));
        assert!(matches!(
            brent_infallible(|x| x.powi(3) - 0.3, 0.0, 1.0, 1e-15, 2),
            Err(RootError::MaxIterations { .. })
        ));
        let e = brent(
            |x| {
                if x > 0.5 {
                    Err("solve failed")
                } else {
                    Ok(x - 0.7)
                }
            },
            0.0,
            1.0,
            1e-12,
            100,
        );
        assert_eq!(e, Err(RootError::Evaluation("solve failed")));
    }

    #[test]
    fn golden_section_finds_a_minimum() {
        let (x, fx) = golden_minimum(|x| (x - 0.3).powi(2) + 1.0, 0.0, 1.0);
        assert!((x - 0.3).abs() < 1e-7 && (fx - 1.0).abs() < 1e-13);
    }
}
