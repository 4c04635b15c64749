//! Tests of the bending model against independent truth: the Hankel-transform linear
//! stiffness, truncation independence, the membrane limit (scipy reference), mirror buckling.

use super::*;

/// F(Δ = 4) of the membrane shell (τ = ∞), from the independent scipy computation in
/// `bench/REFERENCE.md` (section B, `bench/ref_axisym.py`; trusted to ~1e-10).
const MEMBRANE_F4: f64 = 6.40834579865;

fn shell(tau: f64) -> BendingShell {
    BendingShell::new(tau, 0.3).expect("valid parameters")
}

#[test]
fn linear_stiffness_formula_limits() {
    // Continuity through τ = 4 and the two branches.
    assert!((linear_stiffness(4.0 + 1e-7) - PI).abs() < 1e-5);
    assert!((linear_stiffness(4.0 - 1e-7) - PI).abs() < 1e-5);
    // τ = 2: s' = √3, π√3/(π/3) = 3√3.
    assert!((linear_stiffness(2.0) - 3.0 * 3f64.sqrt()).abs() < 1e-12);
    // Reissner: τ F/Δ → 8 as τ → 0.
    assert!((1e-4 * linear_stiffness(1e-4) - 8.0).abs() < 1e-3);
    // Membrane: F/Δ ≈ π/ln(τ/2) as τ → ∞.
    let t = 1e4;
    assert!((linear_stiffness(t) * (t / 2.0).ln() / PI - 1.0).abs() < 1e-6);
}

/// Small-Δ stiffness against the Hankel-transform formula, at the brief's τ and on the
/// τ < 4 (arctan) branch. The O(Δ) nonlinear correction is removed by Richardson
/// extrapolation from Δ = 1e-3 and 2e-3.
#[test]
fn linear_stiffness_matches_hankel_transform() {
    for &tau in &[0.5, 2.0, 5.0, 10.0, 52.5, 378.0] {
        let sh = shell(tau);
        let d = 1e-3;
        let s1 = sh.solve_depth(d, None, 1e-8).expect("converges");
        let s2 = sh.solve_depth(2.0 * d, Some(&s1), 1e-8).expect("converges");
        let k = linear_stiffness(tau);
        let raw = s1.stiffness() / k - 1.0;
        let extrap = (2.0 * s1.stiffness() - s2.stiffness()) / k - 1.0;
        eprintln!("tau {tau}: F/D(1e-3) = {:.10}, formula {k:.10}, rel {raw:.3e}, Richardson rel {extrap:.3e}", s1.stiffness());
        assert!(raw.abs() < 5e-3, "tau {tau}: rel error {raw:e}");
        assert!(extrap.abs() < 2e-4, "tau {tau}: extrapolated rel error {extrap:e}");
    }
}

/// Doubling the truncation radius changes F by < 1e-6 relative (the far-field conditions
/// make the truncation error ~exp(−2μρ∞)).
#[test]
fn truncation_radius_is_invisible() {
    for &tau in &[5.0, 52.5] {
        let base = shell(tau);
        let mut prev: Option<BendingSolution> = None;
        let mut prev_wide: Option<BendingSolution> = None;
        for &d in &[1.0, 4.0, 20.0] {
            let s1 = base.solve_depth(d, prev.as_ref(), 1e-8).expect("converges");
            // The wide solve follows its own continuation path, so its mesh is its own.
            let wide = base.clone().with_rho_inf(2.0 * s1.rho_inf).expect("valid radius");
            let s2 = wide.solve_depth(d, prev_wide.as_ref(), 1e-8).expect("converges");
            let rel = (s2.force / s1.force - 1.0).abs();
            eprintln!(
                "tau {tau} Delta {d}: rho_inf {:.2} F = {:.12}, rho_inf {:.2} F = {:.12}, rel {rel:.2e}",
                s1.rho_inf, s1.force, s2.rho_inf, s2.force
            );
            assert!(rel < 1e-6, "tau {tau}, Delta {d}: rel change {rel:e}");
            // The far field really is reached: Z(ρ∞) and Z'(ρ∞) vanish.
            let n = s1.z.len() - 1;
            assert!(s1.z[n].abs() < 1e-8 * d && s1.slope[n].abs() < 1e-8 * d);
            prev = Some(s1);
            prev_wide = Some(s2);
        }
    }
}

/// As τ → ∞, F(Δ = 4) approaches the membrane value, monotonically.
#[test]
fn large_tau_approaches_membrane() {
    let mut prev: Option<BendingSolution> = None;
    let mut diffs = vec![];
    for &tau in &[100.0, 300.0, 1000.0, 3000.0] {
        let s = shell(tau).solve_depth(4.0, prev.as_ref(), 1e-7).expect("converges");
        let diff = s.force - MEMBRANE_F4;
        eprintln!("tau {tau}: F(4) = {:.8}, F - F_membrane = {diff:.3e}, nodes {}", s.force, s.stats.nodes);
        diffs.push(diff);
        prev = Some(s);
    }
    for w in diffs.windows(2) {
        assert!(w[1].abs() < 0.5 * w[0].abs(), "{diffs:?}");
    }
    assert!(diffs.iter().all(|&d| d > 0.0), "bending stiffens: {diffs:?}");
    assert!(diffs[3] / MEMBRANE_F4 < 1e-3, "{diffs:?}");
}

/// Mirror buckling: F/Δ → π as Δ → ∞ (the trend, not the value). Prints the table.
#[test]
#[ignore = "slow: a sweep to Delta = 100 (run with --ignored --nocapture)"]
fn mirror_buckling_trend() {
    for &tau in &[52.5, 378.0] {
        let sh = shell(tau);
        let deltas = [5.0, 10.0, 20.0, 50.0, 100.0];
        let (sols, err) = sh.sweep_depth(&deltas, 1e-6);
        assert!(err.is_none(), "tau {tau}: {err:?}");
        eprintln!("tau = {tau}");
        eprintln!("  Delta      F/Delta     pi - F/Delta   min sigma_tt (at rho)   nodes");
        for s in &sols {
            eprintln!(
                "  {:6.1}   {:.6}   {:.6}     {:+.4} ({:.3})        {}",
                s.delta,
                s.stiffness(),
                PI - s.stiffness(),
                s.min_hoop_stress,
                s.min_hoop_at,
                s.stats.nodes
            );
        }
        let gaps: Vec<f64> = sols.iter().map(|s| PI - s.stiffness()).collect();
        for w in gaps.windows(2) {
            assert!(w[1] < w[0], "tau {tau}: F/Delta must approach pi: {gaps:?}");
        }
        assert!(gaps.iter().all(|&g| g > 0.0), "from below: {gaps:?}");
    }
}



