//! Tables of a smooth function on a uniform grid, interpolated by cubic Hermite pieces
//! whose slopes are fourth-order finite differences of the tabulated values (five-point
//! centred, one-sided at the ends): C¹, with an interpolation error O(h⁴).
//!
//! The error is estimated when the table is built, by the *skip-one* test: the table built
//! from every other node is evaluated at the skipped nodes and compared with their values.
//! The half table has twice the spacing, so for an O(h⁴) method it overestimates the error
//! of the full table by ≈ 2⁴ = 16; the number stored is that overestimate, not divided by 16.

use serde::{Deserialize, Serialize};

/// Values `y_k = y(x0 + k h)`, k = 0..n, with the estimated interpolation error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Table {
    pub x0: f64,
    pub h: f64,
    pub y: Vec<f64>,
    /// The slopes at the nodes (fourth-order differences), from [`Table::new`].
    pub dy: Vec<f64>,
    /// Largest |interpolated − exact| of the half-resolution table at the skipped nodes.
    pub error_estimate: f64,
}

/// Fourth-order finite-difference slopes of `y` on a uniform grid of spacing `h`.
fn slopes(y: &[f64], h: f64) -> Vec<f64> {
    let n = y.len();
    (0..n)
        .map(|k| {
            if n < 5 {
                // Too short for fourth order: second-order differences.
                if n < 2 {
                    0.0
                } else if k == 0 {
                    (y[1] - y[0]) / h
                } else if k == n - 1 {
                    (y[n - 1] - y[n - 2]) / h
                } else {
                    (y[k + 1] - y[k - 1]) / (2.0 * h)
                }
            } else if k >= 2 && k + 2 < n {
                (y[k - 2] - 8.0 * y[k - 1] + 8.0 * y[k + 1] - y[k + 2]) / (12.0 * h)
            } else if k < 2 {
                // One-sided, exact for quartics: offsets 0..4 from node `k`'s side.
                let s = &y[0..5];
                let j = k as f64;
                one_sided(s, j) / h
            } else {
                let s = &y[n - 5..n];
                let j = (k - (n - 5)) as f64;
                one_sided(s, j) / h
            }
        })
        .collect()
}

/// Derivative at position `j` (0..4) of the quartic through s[0..5] at 0, 1, 2, 3, 4.
fn one_sided(s: &[f64], j: f64) -> f64 {
    // Lagrange basis derivatives at x = j.
    let nodes = [0.0, 1.0, 2.0, 3.0, 4.0];
    let mut d = 0.0;
    for (i, &xi) in nodes.iter().enumerate() {
        // l_i'(j) = sum_{m≠i} prod_{k≠i,m} (j − x_k) / prod_{k≠i} (x_i − x_k)
        let mut denom = 1.0;
        for (k, &xk) in nodes.iter().enumerate() {
            if k != i {
                denom *= xi - xk;
            }
        }
        let mut num = 0.0;
        for (m, _) in nodes.iter().enumerate() {
            if m == i {
                continue;
            }
            let mut prod = 1.0;
            for (k, &xk) in nodes.iter().enumerate() {
                if k != i && k != m {
                    prod *= j - xk;
                }
            }
            num += prod;
        }
        d += s[i] * num / denom;
    }
    d
}

impl Table {
    /// The table of `y` at `x0 + k h`, with its skip-one error estimate.
    pub fn new(x0: f64, h: f64, y: Vec<f64>) -> Self {
        let dy = slopes(&y, h);
        let mut t = Table {
            x0,
            h,
            y,
            dy,
            error_estimate: 0.0,
        };
        t.error_estimate = t.skip_one_error();
        t
    }

    fn skip_one_error(&self) -> f64 {
        if self.y.len() < 9 {
            return f64::INFINITY;
        }
        let even: Vec<f64> = self.y.iter().step_by(2).copied().collect();
        let dy = slopes(&even, 2.0 * self.h);
        let half = Table {
            x0: self.x0,
            h: 2.0 * self.h,
            y: even,
            dy,
            error_estimate: 0.0,
        };
        let mut worst: f64 = 0.0;
        let last_even = (self.y.len() - 1) / 2 * 2;
        for k in (1..last_even).step_by(2) {
            let (v, _) = half.eval(self.x(k));
            worst = worst.max((v - self.y[k]).abs());
        }
        worst
    }

    /// The node `k`.
    pub fn x(&self, k: usize) -> f64 {
        self.x0 + k as f64 * self.h
    }

    /// The last node.
    pub fn x_end(&self) -> f64 {
        self.x(self.y.len() - 1)
    }

    /// Whether `x` lies in [x0, x_end].
    pub fn covers(&self, x: f64) -> bool {
        x >= self.x0 && x <= self.x_end()
    }

    /// The value and the derivative at `x`; outside the table, the tangent line at the
    /// nearer end (callers decide whether that is acceptable).
    pub fn eval(&self, x: f64) -> (f64, f64) {
        let n = self.y.len();
        if x <= self.x0 {
            return (self.y[0] + self.dy[0] * (x - self.x0), self.dy[0]);
        }
        let xe = self.x_end();
        if x >= xe {
            return (self.y[n - 1] + self.dy[n - 1] * (x - xe), self.dy[n - 1]);
        }
        let s = (x - self.x0) / self.h;
        let k = (s.floor() as usize).min(n - 2);
        let t = s - k as f64;
        let (y0, y1) = (self.y[k], self.y[k + 1]);
        let (m0, m1) = (self.dy[k] * self.h, self.dy[k + 1] * self.h);
        let t2 = t * t;
        let t3 = t2 * t;
        let v = (2.0 * t3 - 3.0 * t2 + 1.0) * y0
            + (t3 - 2.0 * t2 + t) * m0
            + (-2.0 * t3 + 3.0 * t2) * y1
            + (t3 - t2) * m1;
        let dv = (6.0 * t2 - 6.0 * t) * y0
            + (3.0 * t2 - 4.0 * t + 1.0) * m0
            + (-6.0 * t2 + 6.0 * t) * y1
            + (3.0 * t2 - 2.0 * t) * m1;
        (v, dv / self.h)
    }
}

/// Four-point Lagrange weights (and their derivatives) at `t` ∈ [0, 1] between the middle
/// nodes of the stencil −1, 0, 1, 2 (unit spacing): the interpolation across tables.
pub fn lagrange4(t: f64) -> ([f64; 4], [f64; 4]) {
    let nodes = [-1.0, 0.0, 1.0, 2.0];
    let mut w = [0.0; 4];
    let mut dw = [0.0; 4];
    for i in 0..4 {
        let mut denom = 1.0;
        for k in 0..4 {
            if k != i {
                denom *= nodes[i] - nodes[k];
            }
        }
        let mut prod = 1.0;
        for (k, &xk) in nodes.iter().enumerate() {
            if k != i {
                prod *= t - xk;
            }
        }
        let mut dsum = 0.0;
        for m in 0..4 {
            if m == i {
                continue;
            }
            let mut p = 1.0;
            for (k, &xk) in nodes.iter().enumerate() {
                if k != i && k != m {
                    p *= t - xk;
                }
            }
            dsum += p;
        }
        w[i] = prod / denom;
        dw[i] = dsum / denom;
    }
    (w, dw)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_read_back_from_its_json_is_bit_equal() {
        // The cache must give back the very numbers it was given (serde_json's
        // `float_roundtrip`): values of every magnitude and the last bits of each.
        let y: Vec<f64> = (0..200)
            .map(|k| (0.37 * k as f64).exp().sin() * 10f64.powi(k % 40 - 20) + 1e-3 / 3.0)
            .collect();
        let t = Table::new(-1.0 / 3.0, 0.1 + 1e-17, y);
        let back: Table =
            serde_json::from_str(&serde_json::to_string(&t).expect("written")).expect("read");
        assert_eq!(back, t);
    }

    #[test]
    fn hermite_error_falls_like_h4_and_the_estimate_bounds_it() {
        // sin on [0, 3]: the error of the interpolant at off-node points falls ~16× per halving.
        let err = |n: usize| {
            let h = 3.0 / (n - 1) as f64;
            let t = Table::new(0.0, h, (0..n).map(|k| (k as f64 * h).sin()).collect());
            let worst = (0..997)
                .map(|i| {
                    let x = 3.0 * i as f64 / 996.0;
                    (t.eval(x).0 - x.sin()).abs()
                })
                .fold(0.0, f64::max);
            (worst, t.error_estimate)
        };
        let (e1, est1) = err(41);
        let (e2, _) = err(81);
        let order = (e1 / e2).log2();
        assert!(order > 3.6 && order < 4.6, "observed order {order}");
        assert!(est1 >= e1, "estimate {est1} below the true error {e1}");
    }

    #[test]
    fn derivative_matches_the_function_derivative() {
        let n = 41;
        let h = 2.0 / (n - 1) as f64;
        let t = Table::new(0.0, h, (0..n).map(|k| (k as f64 * h).exp()).collect());
        for x in [0.013, 0.5, 1.234, 1.99] {
            let (_, d) = t.eval(x);
            assert!((d - x.exp()).abs() < 2e-5 * x.exp(), "x = {x}: {d}");
        }
    }

    #[test]
    fn lagrange4_is_exact_for_cubics() {
        let p = |x: f64| 1.0 - 2.0 * x + 0.5 * x * x * x;
        let dp = |x: f64| -2.0 + 1.5 * x * x;
        for t in [0.0, 0.3, 0.77, 1.0] {
            let (w, dw) = lagrange4(t);
            let v: f64 = (0..4).map(|i| w[i] * p(i as f64 - 1.0)).sum();
            let d: f64 = (0..4).map(|i| dw[i] * p(i as f64 - 1.0)).sum();
            assert!((v - p(t)).abs() < 1e-13 && (d - dp(t)).abs() < 1e-12);
        }
    }
}
