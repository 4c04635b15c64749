//! Onset bookkeeping of the loading path: the eigenpairs of a recorded state computed
//! afresh, and the onset located from the stable states before the first wrinkled one.

use super::StepResult;
use crate::model::ShellModel;
use crate::modes::{symmetric_product, EigenOptions, Eigenpairs};
use crate::solver::Newton;
use crate::stability::{analyse_with, crossing, Onset, Stability};

/// The lowest eigenpairs' summary at the state `x` (assembled and factorized anew).
pub(super) fn stability_at(
    model: &ShellModel,
    newton: &mut Newton,
    x: &[f64],
    metric: &[f64],
    opts: &EigenOptions,
) -> Option<Stability> {
    eigenpairs_at(model, newton, x, metric, opts).map(|(s, _)| s)
}

/// [`stability_at`] with the eigenpairs.
fn eigenpairs_at(
    model: &ShellModel,
    newton: &mut Newton,
    x: &[f64],
    metric: &[f64],
    opts: &EigenOptions,
) -> Option<(Stability, Eigenpairs)> {
    let mut g = vec![0.0; x.len()];
    let mut h = vec![0.0; model.pattern.nnz()];
    model.assemble(x, &mut g, &mut h);
    let opts = EigenOptions {
        factored_at_zero: false,
        ..*opts
    };
    analyse_with(model, &mut newton.fact, &h, metric, &opts).ok()
}

/// The eigenvalue of the mode `v` (zero at the fixed DOFs) at the state `x`: its Rayleigh
/// quotient `vᵀ H(x) v / vᵀ M v` with the lumped metric `M` (one assembly and one Hessian
/// product; see [`crate::stability`], "Onset").
pub(super) fn mode_eigenvalue(model: &ShellModel, x: &[f64], metric: &[f64], v: &[f64]) -> f64 {
    let mut g = vec![0.0; x.len()];
    let mut h = vec![0.0; model.pattern.nnz()];
    model.assemble(x, &mut g, &mut h);
    let mut hv = vec![0.0; v.len()];
    symmetric_product(model, &h, v, &mut hv);
    rayleigh_quotient(v, &hv, metric)
}

/// `vᵀ (H v) / vᵀ M v` for the product `hv` = H v and the diagonal metric `metric`.
fn rayleigh_quotient(v: &[f64], hv: &[f64], metric: &[f64]) -> f64 {
    let num: f64 = v.iter().zip(hv).map(|(a, b)| a * b).sum();
    let den: f64 = v.iter().zip(metric).map(|(a, m)| m * a * a).sum();
    num / den
}

/// The onset from the stable steps before the first wrinkled state `r` (see
/// [`crate::stability`]): interpolated if an unstable state of the branch was solved beyond
/// the last stable one; otherwise extrapolated from the last two stable states if the lowest
/// mode of both has the azimuthal number of `r` (the same eigenvalue branch: the lowest
/// eigenvalue further from the onset may belong to a long-wave membrane mode, and a line
/// through eigenvalues of two different modes means nothing); else the midpoint between the
/// last stable state and `r`.
///
/// The interpolation takes the critical mode's own eigenvalue at the stable end where
/// `stable_critical` (its depth and that eigenvalue, [`mode_eigenvalue`]) gives it for the
/// last stable state ([`interpolated_onset`]).
pub(super) fn locate_onset(
    steps: &[StepResult],
    beyond: Option<(f64, f64)>,
    stable_critical: Option<(f64, f64)>,
    r: &StepResult,
) -> Onset {
    let stable: Vec<(f64, f64, Option<usize>)> = steps
        .iter()
        .filter(|s| s.step > 0)
        .filter_map(|s| {
            s.stability
                .as_ref()
                .map(|st| (s.depth, st.lowest(), st.mode_m))
        })
        .filter(|(_, l, _)| *l > 0.0)
        .collect();
    let last = stable.last().copied().unwrap_or((0.0, 0.0, None));
    let m = r.wrinkle_m;
    let n = stable.len();
    let same_mode = n >= 2 && m.is_some() && stable[n - 2].2 == m && last.2 == m;
    // an unstable state bisected on its certificate alone has no λ₁ (NaN)
    let beyond_eigenvalue = beyond.map(|b| b.1).filter(|l| l.is_finite());
    let critical = stable_critical
        .filter(|c| c.0 == last.0 && last.0 > 0.0)
        .map(|c| c.1);
    let (depth, method) = match beyond {
        Some(b) if b.0 > last.0 && b.1.is_finite() => (
            interpolated_onset((last.0, last.1), critical, b),
            "interpolated",
        ),
        _ if same_mode => (
            crossing((stable[n - 2].0, stable[n - 2].1), (last.0, last.1)).min(r.depth),
            "extrapolated",
        ),
        _ => (0.5 * (last.0 + r.depth), "midpoint"),
    };
    Onset {
        depth,
        stable_depth: last.0,
        stable_eigenvalue: (last.0 > 0.0).then_some(last.1),
        stable_critical_eigenvalue: critical,
        beyond_depth: beyond.map(|b| b.0).unwrap_or(r.depth),
        beyond_eigenvalue,
        m,
        method: method.into(),
        switched: r.switched,
    }
}

/// The crossing of the critical mode's eigenvalue between the stable end `(δ_a, λ₁)` and the
/// unstable end `(δ_b, λ_b < 0)` of a bracket ([`crossing`]): with `critical`, that mode's
/// own eigenvalue at δ_a (> 0 at a stable state) in place of λ₁ there.
pub(super) fn interpolated_onset(
    stable: (f64, f64),
    critical: Option<f64>,
    beyond: (f64, f64),
) -> f64 {
    let at_stable = critical.filter(|l| *l > 0.0).unwrap_or(stable.1);
    crossing((stable.0, at_stable), beyond)
}

/// The λ₁ of the bracket's unstable end where it was bisected on its certificate alone
/// (NaN in `beyond`; its state kept in `state`): analysed now, with the first shift `opts`
/// carries, that the onset can be interpolated; its lowest eigenvector (the critical mode)
/// goes to `mode`.
pub(super) fn complete_beyond(
    model: &ShellModel,
    newton: &mut Newton,
    metric: &[f64],
    opts: &EigenOptions,
    beyond: &mut Option<(f64, f64)>,
    state: &mut Option<Vec<f64>>,
    mode: &mut Option<Vec<f64>>,
) {
    if let (Some(b), Some(xb)) = (beyond.as_mut(), state.take()) {
        if b.1.is_nan() {
            if let Some((st, ep)) = eigenpairs_at(model, newton, &xb, metric, opts) {
                b.1 = st.lowest();
                *mode = ep.vectors.into_iter().next();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A synthetic two-mode family `H(δ) v = λ M v` (M = diag(m₁, m₂)): `H = S Q(θ) diag(λ_u,
    /// λ_c) Q(θ)ᵀ S`, S = M^½, whose eigenvectors `S⁻¹ Q(θ) e_i` rotate with δ. An unrelated
    /// mode λ_u ≈ 1.9e6 Pa/m is the lowest at the bracket's stable end (as the m = 11 mode on
    /// the 66.5k-node τ = 52.5 mesh), the critical λ_c = a (δ_c − δ) − b (δ_c − δ)² crosses
    /// zero at δ_c = 3.775 (slope as the m = 10 values there, 3.3e8 Pa/m per unit Δ).
    struct Family {
        m: [f64; 2],
    }

    impl Family {
        const DC: f64 = 3.775;
        fn unrelated(d: f64) -> f64 {
            1.872e6 + 2e6 * (d - 3.7)
        }
        fn critical(d: f64) -> f64 {
            3.3e8 * (Self::DC - d) - 1e9 * (Self::DC - d).powi(2)
        }
        fn angle(d: f64) -> f64 {
            0.4 + 2.0 * (d - 3.7)
        }
        /// H(δ) as a dense 2×2 matrix
        fn h(&self, d: f64) -> [[f64; 2]; 2] {
            let (c, s) = (Self::angle(d).cos(), Self::angle(d).sin());
            let q = [[c, -s], [s, c]];
            let l = [Self::unrelated(d), Self::critical(d)];
            let sq = [self.m[0].sqrt(), self.m[1].sqrt()];
            let mut h = [[0.0; 2]; 2];
            for i in 0..2 {
                for j in 0..2 {
                    h[i][j] = sq[i] * sq[j] * (0..2).map(|k| q[i][k] * l[k] * q[j][k]).sum::<f64>();
                }
            }
            h
        }
        /// the critical mode's eigenvector at δ (M-normalized)
        fn critical_mode(&self, d: f64) -> Vec<f64> {
            let (c, s) = (Self::angle(d).cos(), Self::angle(d).sin());
            vec![-s / self.m[0].sqrt(), c / self.m[1].sqrt()]
        }
        fn lowest(d: f64) -> f64 {
            Self::unrelated(d).min(Self::critical(d))
        }
        fn product(&self, d: f64, v: &[f64]) -> Vec<f64> {
            let h = self.h(d);
            vec![
                h[0][0] * v[0] + h[0][1] * v[1],
                h[1][0] * v[0] + h[1][1] * v[1],
            ]
        }
    }

    /// The Rayleigh quotient with the metric is the eigenvalue of an eigenvector; the onset
    /// interpolated with the critical mode's quotient at the stable end is closer to the
    /// finely bisected crossing (an interval 10× narrower, bisected on the sign of λ₁ and
    /// interpolated there) than the one with λ₁ of the stable end, and inside the bracket.
    /// The bracket is the 66.5k run's, Δ 3.748 … 3.8125; there the old estimate is 3.7565
    /// (main's 3.758 on that mesh), the new one 3.7718 against the fine 3.7750.
    #[test]
    fn the_onset_follows_the_critical_mode_across_the_bracket() {
        let f = Family { m: [2.0, 0.5] };
        for d in [3.7, 3.75, 3.8] {
            let v = f.critical_mode(d);
            let l = rayleigh_quotient(&v, &f.product(d, &v), &f.m);
            assert!((l / Family::critical(d) - 1.0).abs() < 1e-12, "{l}");
        }
        let (da, db) = (3.748, 3.8125);
        assert!(
            Family::unrelated(da) < Family::critical(da),
            "λ₁ at δ_a is the other mode"
        );
        let beyond = (db, Family::lowest(db));
        assert!(beyond.1 < 0.0 && Family::lowest(da) > 0.0);
        // the unstable end's lowest eigenvector, its quotient at the stable end
        let v = f.critical_mode(db);
        let at_stable = rayleigh_quotient(&v, &f.product(da, &v), &f.m);
        let new = interpolated_onset((da, Family::lowest(da)), Some(at_stable), beyond);
        let old = interpolated_onset((da, Family::lowest(da)), None, beyond);
        // the fine crossing: bisection on the sign of λ₁ to a tenth of the relative width
        let resolution = (db - da) / db;
        let (mut lo, mut hi) = (da, db);
        while hi - lo > 0.1 * resolution * hi {
            let mid = 0.5 * (lo + hi);
            if Family::lowest(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let fine = crossing((lo, Family::lowest(lo)), (hi, Family::lowest(hi)));
        println!(
            "old {old:.5}, new {new:.5}, fine {fine:.5}, exact {}",
            Family::DC
        );
        assert!((fine - Family::DC).abs() < 1e-3, "fine {fine}");
        assert!(
            (new - fine).abs() < (old - fine).abs(),
            "new {new}, old {old}"
        );
        assert!((da..=db).contains(&new), "{new}");
        // without the critical mode's eigenvalue, or with a non-positive one: λ₁
        assert_eq!(
            interpolated_onset((da, Family::lowest(da)), Some(-1.0), beyond),
            old
        );
    }
}
