//! Levenberg–Marquardt for small dense problems (Moré, *The Levenberg–Marquardt algorithm:
//! implementation and theory*, Lecture Notes in Math. 630, 1978): minimize ½‖r(x)‖² with the
//! step `(JᵀJ + λ D) s = −Jᵀr`, `D = diag(JᵀJ)` (scale invariance), λ raised ×10 on a rejected
//! step and lowered ×0.3 on an accepted one.
//!
//! Our own rather than a crate: the fits have at most three unknowns, and the profile
//! likelihood needs the same solver with some unknowns held, which a mask does here; the
//! maintained crate (`levenberg-marquardt`) would bring nalgebra for 3×3 systems.

/// A least-squares problem: residuals and their Jacobian (row-major, n × k) at x.
pub trait Residuals {
    fn n(&self) -> usize;
    /// Fill `r` (n) and `jac` (n × k, row-major); an error aborts the solve.
    fn eval(&self, x: &[f64], r: &mut [f64], jac: &mut [f64]) -> Result<(), String>;
}

/// The outcome of a solve.
#[derive(Debug, Clone)]
pub struct Report {
    pub x: Vec<f64>,
    /// ‖r‖² at x.
    pub chi2: f64,
    pub iterations: usize,
    pub evaluations: usize,
    pub converged: bool,
    pub message: String,
}

/// Controls.
#[derive(Debug, Clone, Copy)]
pub struct Options {
    pub max_iterations: usize,
    /// Converged when a step changes χ² by less than `ftol` relative and every free unknown by
    /// less than `xtol` (absolute: the unknowns are logarithms or scaled).
    pub ftol: f64,
    pub xtol: f64,
    /// The largest change of any unknown in one step (a trust region in the log unknowns:
    /// it keeps trial steps near the data, where the model's tables are).
    pub max_step: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            max_iterations: 200,
            ftol: 1e-14,
            xtol: 1e-11,
            max_step: 0.5,
        }
    }
}

/// Solve k×k `a s = b` (symmetric positive definite) by Cholesky; None if not SPD.
pub fn cholesky_solve(a: &[f64], b: &[f64], k: usize) -> Option<Vec<f64>> {
    let mut l = vec![0.0; k * k];
    for i in 0..k {
        for j in 0..=i {
            let mut s = a[i * k + j];
            for m in 0..j {
                s -= l[i * k + m] * l[j * k + m];
            }
            if i == j {
                if s <= 0.0 || !s.is_finite() {
                    return None;
                }
                l[i * k + i] = s.sqrt();
            } else {
                l[i * k + j] = s / l[j * k + j];
            }
        }
    }
    let mut y = b.to_vec();
    for i in 0..k {
        for m in 0..i {
            y[i] -= l[i * k + m] * y[m];
        }
        y[i] /= l[i * k + i];
    }
    for i in (0..k).rev() {
        for m in i + 1..k {
            y[i] -= l[m * k + i] * y[m];
        }
        y[i] /= l[i * k + i];
    }
    Some(y)
}

/// Minimize from `x0`, varying only the unknowns with `free[i]`.
pub fn minimize(
    problem: &dyn Residuals,
    x0: &[f64],
    free: &[bool],
    opts: Options,
) -> Result<Report, String> {
    let k = x0.len();
    let n = problem.n();
    let idx: Vec<usize> = (0..k).filter(|&i| free[i]).collect();
    let kf = idx.len();
    let mut x = x0.to_vec();
    let (mut r, mut jac) = (vec![0.0; n], vec![0.0; n * k]);
    problem.eval(&x, &mut r, &mut jac)?;
    let mut evaluations = 1;
    let mut chi2: f64 = r.iter().map(|v| v * v).sum();
    if kf == 0 {
        return Ok(Report {
            x,
            chi2,
            iterations: 0,
            evaluations,
            converged: true,
            message: "nothing to fit".into(),
        });
    }
    let mut lambda = 1e-3;
    let (mut rt, mut jt) = (vec![0.0; n], vec![0.0; n * k]);
    for it in 1..=opts.max_iterations {
        // Normal equations over the free unknowns.
        let mut a = vec![0.0; kf * kf];
        let mut g = vec![0.0; kf];
        for row in 0..n {
            for (p, &ip) in idx.iter().enumerate() {
                let jp = jac[row * k + ip];
                g[p] += jp * r[row];
                for (q, &iq) in idx.iter().enumerate() {
                    a[p * kf + q] += jp * jac[row * k + iq];
                }
            }
        }
        let mut accepted = false;
        for _ in 0..40 {
            let mut m = a.clone();
            for p in 0..kf {
                m[p * kf + p] += lambda * a[p * kf + p].max(1e-300);
            }
            let Some(s) = cholesky_solve(&m, &g.iter().map(|v| -v).collect::<Vec<_>>(), kf) else {
                lambda *= 10.0;
                continue;
            };
            let mut xt = x.clone();
            for (p, &ip) in idx.iter().enumerate() {
                xt[ip] += s[p];
            }
            let ok = problem.eval(&xt, &mut rt, &mut jt).is_ok();
            evaluations += 1;
            let chi2t: f64 = if ok {
                rt.iter().map(|v| v * v).sum()
            } else {
                f64::INFINITY
            };
            if chi2t.is_finite() && chi2t <= chi2 {
                let dchi = chi2 - chi2t;
                let dx = s.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                x = xt;
                std::mem::swap(&mut r, &mut rt);
                std::mem::swap(&mut jac, &mut jt);
                chi2 = chi2t;
                lambda = (lambda * 0.3).max(1e-12);
                accepted = true;
                if dx <= opts.xtol || dchi <= opts.ftol * chi2 {
                    return Ok(Report {
                        x,
                        chi2,
                        iterations: it,
                        evaluations,
                        converged: true,
                        message: "step below tolerance".into(),
                    });
                }
                break;
            }
            lambda *= 10.0;
        }
        if !accepted {
            // No decrease possible: at a minimum to rounding.
            return Ok(Report {
                x,
                chi2,
                iterations: it,
                evaluations,
                converged: true,
                message: "no step decreases χ² (minimum to rounding)".into(),
            });
        }
    }
    Ok(Report {
        x,
        chi2,
        iterations: opts.max_iterations,
        evaluations,
        converged: false,
        message: format!("no convergence in {} iterations", opts.max_iterations),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock as residuals (10(y − x²), 1 − x): minimum at (1, 1).
    struct Rosen;
    impl Residuals for Rosen {
        fn n(&self) -> usize {
            2
        }
        fn eval(&self, x: &[f64], r: &mut [f64], j: &mut [f64]) -> Result<(), String> {
            r[0] = 10.0 * (x[1] - x[0] * x[0]);
            r[1] = 1.0 - x[0];
            j.copy_from_slice(&[-20.0 * x[0], 10.0, -1.0, 0.0]);
            Ok(())
        }
    }

    #[test]
    fn finds_the_rosenbrock_minimum() {
        let rep =
            minimize(&Rosen, &[-1.2, 1.0], &[true, true], Options::default()).expect("solves");
        assert!(rep.converged);
        assert!(
            (rep.x[0] - 1.0).abs() < 1e-8 && (rep.x[1] - 1.0).abs() < 1e-8,
            "{rep:?}"
        );
    }

    /// A straight line through noisy-free points, slope held: the intercept is the mean.
    struct Line;
    impl Residuals for Line {
        fn n(&self) -> usize {
            3
        }
        fn eval(&self, x: &[f64], r: &mut [f64], j: &mut [f64]) -> Result<(), String> {
            for (i, (t, y)) in [(0.0, 1.0), (1.0, 3.5), (2.0, 4.0)].iter().enumerate() {
                r[i] = x[0] + x[1] * t - y;
                j[2 * i] = 1.0;
                j[2 * i + 1] = *t;
            }
            Ok(())
        }
    }

    #[test]
    fn held_unknowns_stay_and_the_rest_is_least_squares() {
        let rep = minimize(&Line, &[0.0, 2.0], &[true, false], Options::default()).expect("solves");
        // min over a of Σ(a + 2t − y)²: a = mean(y − 2t) = (1 + 1.5 + 0)/3.
        assert!((rep.x[0] - 2.5 / 3.0).abs() < 1e-10 && rep.x[1] == 2.0);
        let full = minimize(&Line, &[0.0, 0.0], &[true, true], Options::default()).expect("solves");
        // Ordinary least squares: slope Sxy/Sxx = 3/2, intercept ȳ − 1.5 t̄ = 17/6 − 3/2 = 4/3.
        assert!((full.x[1] - 1.5).abs() < 1e-10 && (full.x[0] - 4.0 / 3.0).abs() < 1e-10);
    }
}
