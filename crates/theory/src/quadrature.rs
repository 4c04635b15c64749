//! The quadrature rules of the theory: composite Simpson (for the smooth integrands of the
//! large-indentation constants, [`crate::asymptotics`]) and composite Gauss–Legendre (for the
//! energies, [`crate::energies`], with graded or geometric panels for the singular and
//! logarithmic integrands there).

/// Composite Simpson's rule `∫_a^b f` with `n` intervals (`n` rounded up to an even number
/// ≥ 2): error `−(b − a)h⁴ f⁗/180`, exact for cubics.
pub fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let n = n.max(2).next_multiple_of(2);
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        s += w * f(a + i as f64 * h);
    }
    s * h / 3.0
}

/// Nodes and weights of the 5-point Gauss–Legendre rule on [−1, 1].
const NODES: [f64; 5] = [
    0.0,
    -0.538_469_310_105_683,
    0.538_469_310_105_683,
    -0.906_179_845_938_664,
    0.906_179_845_938_664,
];
const WEIGHTS: [f64; 5] = [
    0.568_888_888_888_889,
    0.478_628_670_499_366,
    0.478_628_670_499_366,
    0.236_926_885_056_189,
    0.236_926_885_056_189,
];

/// `∫_a^b f` with `pieces` 5-point Gauss–Legendre panels. With `graded`, the variable is
/// `x = a + (b − a)u³` (for integrable singularities like `(x − a)^{-1/3}` at `a`); otherwise,
/// when `0 < a` and `b/a > 10`, the panels are spaced geometrically (for `1/x`-like
/// behaviour), and uniformly else.
pub fn gauss_legendre(f: impl Fn(f64) -> f64, a: f64, b: f64, pieces: usize, graded: bool) -> f64 {
    let pieces = pieces.max(1);
    let mut total = 0.0;
    if graded {
        let h = 1.0 / pieces as f64;
        for k in 0..pieces {
            let (u0, u1) = (k as f64 * h, (k + 1) as f64 * h);
            let (c, r) = (0.5 * (u0 + u1), 0.5 * (u1 - u0));
            for (x, w) in NODES.iter().zip(WEIGHTS) {
                let u = c + r * x;
                total += w * r * 3.0 * (b - a) * u * u * f(a + (b - a) * u.powi(3));
            }
        }
        return total;
    }
    let geometric = a > 0.0 && b / a > 10.0;
    for k in 0..pieces {
        let (x0, x1) = if geometric {
            let q = (b / a).powf(1.0 / pieces as f64);
            (a * q.powi(k as i32), a * q.powi(k as i32 + 1))
        } else {
            let h = (b - a) / pieces as f64;
            (a + k as f64 * h, a + (k + 1) as f64 * h)
        };
        let (c, r) = (0.5 * (x0 + x1), 0.5 * (x1 - x0));
        for (x, w) in NODES.iter().zip(WEIGHTS) {
            total += w * r * f(c + r * x);
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact for cubics; fourth order on a smooth integrand: the error falls by 2⁴ = 16 per
    /// halving of h (measured ratios 16.00, 16.00 for ∫_0^1 eˣ).
    #[test]
    fn simpson_is_exact_for_cubics_and_fourth_order() {
        let v = simpson(|x| x.powi(3) - 2.0 * x, 0.0, 2.0, 2);
        assert!((v - 0.0).abs() < 1e-14, "{v}");
        let err = |n| (simpson(f64::exp, 0.0, 1.0, n) - (1f64.exp() - 1.0)).abs();
        let (e1, e2, e3) = (err(8), err(16), err(32));
        for r in [e1 / e2, e2 / e3] {
            assert!((r - 16.0).abs() < 0.1, "ratio {r}");
        }
        // Odd n is rounded up.
        assert_eq!(simpson(|x| x, 0.0, 1.0, 3), simpson(|x| x, 0.0, 1.0, 4));
    }

    #[test]
    fn integrates_polynomials_singularities_and_logs() {
        // Degree 9 exactly on one panel.
        let v = gauss_legendre(|x| x.powi(9) + x.powi(4), 0.0, 2.0, 1, false);
        assert!((v - (2f64.powi(10) / 10.0 + 2f64.powi(5) / 5.0)).abs() < 1e-10);
        // ∫_0^1 x^{-1/3} dx = 3/2.
        let v = gauss_legendre(|x| x.powf(-1.0 / 3.0), 0.0, 1.0, 16, true);
        assert!((v - 1.5).abs() < 1e-10);
        // ∫_{1e-3}^{10} dx/x = ln 1e4.
        let v = gauss_legendre(|x| 1.0 / x, 1e-3, 10.0, 32, false);
        assert!((v - 1e4f64.ln()).abs() < 1e-10);
    }
}
