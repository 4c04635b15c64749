//! The perturbation of a branch switch on the wrinkled branch (a secondary instability):
//! how far along the unstable mode to go before Newton takes over.
//!
//! At the primary onset the perturbation `switch_amplitude · t` along the critical mode is
//! enough: the axisymmetric state is a clean saddle and Newton leaves it. Beyond it, on a
//! wrinkled state that lost stability (measured at τ = 378, Δ = 3.47: λ₁ = −2.9e6 Pa/m), the
//! energy falls so little over 0.3 t along the mode that the perturbed state's residual is
//! already below a loose `rtol` (1e-6 of pR²): the switch solve "converged" after one
//! iteration back on the unstable state (series s5). The amplitude is therefore chosen by the
//! energy along the mode: E(x + s v) at s = 1, 2, 4, … 64 times the switch amplitude, the
//! lowest one taken (E(x + s v) = E + ½ λ₁ s²|v|² + O(s³) falls first, and the nonlinear
//! terms that stabilize the new branch make it rise again): a coarse line search for the
//! minimum along the mode, where the new branch lies.

use crate::model::ShellModel;

/// Doublings of the switch amplitude tried along the mode (up to 64 ×).
const DOUBLINGS: usize = 6;

/// `x + s v` with the multiple `s ∈ {1, 2, 4, …, 2^DOUBLINGS}` of the lowest energy (fixed
/// DOFs untouched), and that multiple.
pub(super) fn lowest_along_mode(model: &ShellModel, x: &[f64], v: &[f64]) -> (Vec<f64>, f64) {
    let at = |s: f64| -> Vec<f64> {
        x.iter()
            .zip(v)
            .enumerate()
            .map(|(d, (a, b))| if model.fixed[d] { *a } else { a + s * b })
            .collect()
    };
    let (mut best_s, mut best_e) = (1.0, model.energy(&at(1.0)).0);
    let mut s = 1.0;
    for _ in 0..DOUBLINGS {
        s *= 2.0;
        let e = model.energy(&at(s)).0;
        if !(e.is_finite() && e < best_e) {
            break;
        }
        (best_s, best_e) = (s, e);
    }
    (at(best_s), best_s)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// From the stress-free cap displaced by −8 v, the energy along v is lowest at the
    /// multiple 8 (the reference, a minimum): it is found among 1, 2, 4, … 64; from the
    /// reference itself the energy only rises and the multiple stays 1.
    #[test]
    fn the_multiple_of_lowest_energy_along_the_mode() {
        let m = ShellModel::clamped_test_cap(0.5, 0.1, 0.0);
        let v: Vec<f64> = (0..m.ndof())
            .map(|d| {
                if m.fixed[d] {
                    0.0
                } else {
                    1e-4 * ((d as f64) * 0.37).sin()
                }
            })
            .collect();
        let start: Vec<f64> = m.x_ref.iter().zip(&v).map(|(x, w)| x - 8.0 * w).collect();
        let (x, s) = lowest_along_mode(&m, &start, &v);
        assert_eq!(s, 8.0);
        let back = x
            .iter()
            .zip(&m.x_ref)
            .fold(0.0f64, |a, (u, w)| a.max((u - w).abs()));
        assert!(back < 1e-15, "{back}");
        assert_eq!(lowest_along_mode(&m, &m.x_ref, &v).1, 1.0);
    }
}
