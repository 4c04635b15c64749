//! Energies of the wrinkled shell against the paper's asymptotic results.

use shellindent_theory::asymptotics::Constants;
use shellindent_theory::energies::{energies, slaving};
use shellindent_theory::tension_field::{TensionField, TensionFieldSolution};
use shellindent_theory::Model;

fn solutions(deltas: &[f64]) -> Vec<TensionFieldSolution> {
    TensionField::default()
        .sweep(deltas)
        .into_iter()
        .map(|s| s.expect("converges"))
        .collect()
}

/// dU_gas/dδ = F at large Δ (main text, after eq. FTUgas), and U_gas/(pRδ²) → 0.995.
#[test]
fn gas_work_is_the_force_potential_at_large_depth() {
    let ft = TensionField::default();
    let c = Constants::compute();
    let mut last = (f64::INFINITY, f64::INFINITY);
    for s in solutions(&[30.0, 300.0, 3000.0]) {
        let d = s.delta;
        let h = 1e-4 * d;
        let up = ft.solve_depth(d + h, Some(&s)).expect("converges");
        let dn = ft.solve_depth(d - h, Some(&s)).expect("converges");
        let g = |x: &TensionFieldSolution| energies(x, 52.5, 0.3).expect("valid").gas;
        let derivative = (g(&up) - g(&dn)) / (2.0 * h);
        let mismatch = (derivative / s.force - 1.0).abs();
        let gas = energies(&s, 52.5, 0.3)
            .expect("valid")
            .gas_over_delta_squared;
        let distance = (gas / c.gas_work - 1.0).abs();
        assert!(
            mismatch < last.0 && distance < last.1,
            "Δ = {d}: {mismatch:e}, {distance:e}"
        );
        last = (mismatch, distance);
    }
    eprintln!(
        "gas work at Δ = 3000: |dU/dΔ / F − 1| = {:.3e}, |U/Δ² / 0.995 − 1| = {:.3e}",
        last.0, last.1
    );
    // Measured 3.2e-4 and 1.8e-3 at Δ = 3000.
    assert!(last.0 < 1e-3 && last.1 < 5e-3, "{last:?}");
}

/// The wrinkle amplitude vanishes at both edges of the annulus, is positive inside, and
/// approaches the SI's large-Δ form m²f̃² ≈ 9(7 − 3√5) Δ² ξ²(1 − ξ²)² (eq. AsyIsoSlaving).
#[test]
fn slaving_condition_has_the_right_zeros_and_limit() {
    let mut last = f64::INFINITY;
    for s in solutions(&[10.0, 100.0, 1000.0, 10000.0]) {
        let (li, lo) = (s.l_inner, s.l_outer);
        let scale = s.delta * s.delta;
        assert!(slaving(&s, li).abs() < 1e-6 * scale && slaving(&s, lo).abs() < 1e-9 * scale);
        let mut worst: f64 = 0.0;
        for k in 1..40 {
            let r = li + (lo - li) * k as f64 / 40.0;
            assert!(slaving(&s, r) > 0.0, "Δ = {}: A({r}) ≤ 0", s.delta);
            let xi = r / lo;
            let si = 9.0 * (7.0 - 3.0 * 5f64.sqrt()) * xi * xi * (1.0 - xi * xi).powi(2);
            if xi > 0.2 && xi < 0.8 {
                worst = worst.max((slaving(&s, r) / scale - si).abs() / si);
            }
        }
        assert!(worst < last, "Δ = {}: {worst} after {last}", s.delta);
        last = worst;
    }
    // At Δ = 1e4, L_O is still 0.5 % short of its limit (tests/tension_field.rs), and
    // ln[ξ²(1 − ξ²)²] has slope up to 7 in ln ξ on (0.2, 0.8): a few per cent remain.
    eprintln!("slaving at Δ = 1e4: worst relative distance to the SI form {last:.3e}");
    // Measured 1.6e-2.
    assert!(last < 0.05, "{last}");
}

/// The optimal wrinkle number grows like τ^{1/2} (Δ²/ln Δ)^{1/4} (main text eq. scaling-m):
/// the prefactor varies slowly while m* itself grows 30-fold.
#[test]
fn wrinkle_number_follows_the_scaling_law() {
    let sols = solutions(&[10.0, 100.0, 1000.0, 10000.0]);
    let e: Vec<_> = sols
        .iter()
        .map(|s| energies(s, 52.5, 0.3).expect("valid"))
        .collect();
    let m: Vec<f64> = e.iter().map(|x| x.wrinkle_number).collect();
    let pref: Vec<f64> = e.iter().map(|x| x.scaling_prefactor).collect();
    assert!(m[3] / m[0] > 20.0, "{m:?}");
    let (lo, hi) = pref
        .iter()
        .fold((f64::INFINITY, 0.0f64), |a, &p| (a.0.min(p), a.1.max(p)));
    eprintln!("wrinkle number prefactors {pref:?}: max/min {:.4}", hi / lo);
    // Measured 1.116 (prefactors 0.822, 0.917, 0.896, 0.875).
    assert!(hi / lo < 1.15, "prefactors {pref:?}");
    // At the optimum the two sub-dominant energies are equal (U ∝ S/m² + B m²).
    for x in &e {
        assert!((x.stretch_at_optimum / x.bend_at_optimum - 1.0).abs() < 1e-12);
    }
    // m* ∝ τ^{1/2} at fixed Δ.
    let e4 = energies(&sols[1], 4.0 * 52.5, 0.3).expect("valid");
    assert!((e4.wrinkle_number / e[1].wrinkle_number - 2.0).abs() < 1e-12);
}

/// The stretching energy of the mean state approaches the paper's annulus estimate
/// π C² ln(L_O/L_I) (eq. FTUelast), and that approaches its large-Δ form
/// π μ² Δ ln(λ_O λ_I Δ) (C = μΔ^{1/2}, L_O/L_I = λ_O λ_I Δ): the Δ ln Δ scaling of the paper.
#[test]
fn stretching_energy_approaches_the_annulus_estimate() {
    let c = Constants::compute();
    let sols = solutions(&[100.0, 1000.0, 10000.0]);
    let (mut last, mut last_asym) = (f64::INFINITY, f64::INFINITY);
    for s in &sols {
        let e = energies(s, 52.5, 0.3).expect("valid");
        let gap = (e.strain / e.strain_annulus - 1.0).abs();
        let d = s.delta;
        let asym =
            std::f64::consts::PI * c.mu * c.mu * d * (c.lambda_outer * c.lambda_inner * d).ln();
        let gap_asym = (e.strain_annulus / asym - 1.0).abs();
        assert!(
            gap < last && gap_asym < last_asym,
            "Δ = {d}: {gap}, {gap_asym}"
        );
        last = gap;
        last_asym = gap_asym;
    }
    eprintln!("stretching at Δ = 1e4: {last:.3e} from the annulus estimate, {last_asym:.3e} from its large-Δ form");
    // Measured 4.3e-2 and 3.4e-2 at Δ = 1e4 (the approach is logarithmic).
    assert!(last < 0.06 && last_asym < 0.05, "{last}, {last_asym}");
}
