//! The wrinkled annulus `L_I < ρ < L_O` of the tension field in closed form: σ_θθ = 0,
//! Ψ = C (SI eq. (9) [WrinkledSrr]), the slope from vertical force balance (SI eq. (10) [WrinkledFB],
//! main text eq. (5) [FTzeta] differentiated), the primitives for Z-continuity and the closure
//! condition (main text eq. (8) [FTclosure]; derived in [`super`]).

use std::f64::consts::PI;

/// Explicit mean shape of the wrinkled annulus for force `force` and `c`: slope and the
/// primitives needed for continuity, closure and the radial displacement.
#[derive(Debug, Clone, Copy)]
pub struct Annulus {
    pub force: f64,
    pub c: f64,
}

impl Annulus {
    pub(super) fn ab(&self) -> (f64, f64) {
        (self.force / (2.0 * PI * self.c), 0.5 / self.c)
    }
    /// `Z'(ρ) = ρ − ρ²/(2C) + F/(2πC)`.
    pub fn slope(&self, rho: f64) -> f64 {
        let (a, b) = self.ab();
        a + rho - b * rho * rho
    }
    /// `∫ Z' dρ` (a primitive).
    pub fn rise(&self, rho: f64) -> f64 {
        let (a, b) = self.ab();
        a * rho + rho * rho / 2.0 - b * rho.powi(3) / 3.0
    }
    /// A primitive of the closure integrand `Z'²/2 − ρZ'`.
    pub fn closure_primitive(&self, rho: f64) -> f64 {
        let (a, b) = self.ab();
        a * a * rho / 2.0 - rho.powi(3) / 6.0 - a * b * rho.powi(3) / 3.0
            + b * b * rho.powi(5) / 10.0
    }
    /// `C ln(L_O/L_I) − ∫ (Z'²/2 − ρZ')`: zero when the radial displacement is continuous.
    pub fn closure(&self, l_i: f64, l_o: f64) -> f64 {
        self.c * (l_o / l_i).ln() - (self.closure_primitive(l_o) - self.closure_primitive(l_i))
    }
    /// The closure as a mean over the annulus, [`Annulus::closure`]`/(L_O − L_I)`:
    /// `C · ⟨1/ρ⟩ − ⟨Z'²/2 − ρZ'⟩` (see "The closure as a mean" in the module docs).
    /// Both means are written without differences of nearly equal numbers, so the value is
    /// accurate down to `L_O = L_I`, where it is the local condition `C/L − (Z'²/2 − LZ')`.
    pub fn mean_closure(&self, l_i: f64, l_o: f64) -> f64 {
        let (a, b) = self.ab();
        // ⟨ρ^{k−1}⟩·k = (L_O^k − L_I^k)/(L_O − L_I) = Σ_{j<k} L_I^j L_O^{k−1−j}.
        let (p, q) = (l_i, l_o);
        let d3 = p * p + p * q + q * q;
        let d5 = p.powi(4) + p.powi(3) * q + p * p * q * q + p * q.powi(3) + q.powi(4);
        let integrand_mean = a * a / 2.0 - (1.0 / 6.0 + a * b / 3.0) * d3 + b * b / 10.0 * d5;
        self.c * log_mean_inverse(l_i, l_o) - integrand_mean
    }
}

/// `⟨1/ρ⟩ = ln(L_O/L_I)/(L_O − L_I) = 2 artanh(x)/(x (L_O + L_I))` with
/// `x = (L_O − L_I)/(L_O + L_I)`; `artanh(x)/x = 1 + x²/3 + x⁴/5 + …` is evaluated by its
/// series for small `|x|`, so there is no 0/0 at `L_O = L_I` (value `1/L`).
fn log_mean_inverse(l_i: f64, l_o: f64) -> f64 {
    let s = l_o + l_i;
    let x = (l_o - l_i) / s;
    let ratio = if x.abs() < 1e-4 {
        let x2 = x * x;
        1.0 + x2 / 3.0 + x2 * x2 / 5.0
    } else {
        x.atanh() / x
    };
    2.0 * ratio / s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The mean closure is the closure over the width where that is well conditioned, and
    /// tends to the local condition `C/L − (Z'²/2 − LZ')` as the width closes, smoothly
    /// (no cancellation: its error stays at round-off for widths down to 1e-14).
    #[test]
    fn mean_closure_is_the_closure_per_width_down_to_zero_width() {
        let a = Annulus {
            force: 4.0,
            c: 0.35,
        };
        let (l_i, l_o) = (0.46, 0.78);
        let quotient = a.closure(l_i, l_o) / (l_o - l_i);
        assert!((a.mean_closure(l_i, l_o) - quotient).abs() < 1e-13 * quotient.abs().max(1.0));
        let l = 0.5;
        let z = a.slope(l);
        let local = a.c / l - (z * z / 2.0 - l * z);
        assert!((a.mean_closure(l, l) - local).abs() < 1e-14 * local.abs());
        for w in [1e-2, 1e-4, 1e-6, 1e-10, 1e-14] {
            let (p, q) = (l - w / 2.0, l + w / 2.0);
            // Second-order in the width about the midpoint value.
            let err = (a.mean_closure(p, q) - local).abs();
            assert!(err < 10.0 * w * w + 1e-14, "width {w}: {err}");
        }
    }

    /// The closed-form primitives against Simpson quadrature of their integrands.
    #[test]
    fn annulus_primitives_match_quadrature() {
        let a = Annulus {
            force: 12.0,
            c: 1.3,
        };
        let (l0, l1) = (0.2, 3.1);
        let simpson = |f: &dyn Fn(f64) -> f64| crate::quadrature::simpson(f, l0, l1, 2000);
        let rise = simpson(&|r| a.slope(r));
        assert!((rise - (a.rise(l1) - a.rise(l0))).abs() < 1e-10);
        let clo = simpson(&|r| 0.5 * a.slope(r).powi(2) - r * a.slope(r));
        assert!((clo - (a.closure_primitive(l1) - a.closure_primitive(l0))).abs() < 1e-9);
    }
}
