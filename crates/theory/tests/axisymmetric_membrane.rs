//! The axisymmetric membrane model against independent truth: a scipy `solve_bvp`
//! computation with another formulation (`bench/ref_axisym.py`, variable ρ^{1/3}, a core
//! condition at small ρ₀ and the exact far field; its numbers in `bench/REFERENCE.md`,
//! converged to ~1e-10).

use shellindent_theory::membrane::MembraneShell;
use shellindent_theory::Model;

/// (Δ, F) from `bench/REFERENCE.md`, section (B).
const FORCES: [(f64, f64); 5] = [
    (1.0, 1.10797200052),
    (2.0, 2.66967567281),
    (4.0, 6.40834579865),
    (10.0, 19.8893193401),
    (20.0, 45.3269846062),
];

#[test]
fn force_matches_the_independent_computation() {
    let m = MembraneShell::default();
    let mut prev = None;
    for (delta, force) in FORCES {
        let s = m.solve_depth(delta, prev.as_ref()).expect("converges");
        let rel = (s.force / force - 1.0).abs();
        assert!(
            rel < 1e-6,
            "Δ = {delta}: F = {} vs {force} (rel {rel:e})",
            s.force
        );
        prev = Some(s);
    }
}

#[test]
fn onset_matches_the_independent_computation() {
    let o = MembraneShell::default().onset(1e-10).expect("converges");
    // Δ_c = 2.51960731518, ρ_c = 0.5724518122, F_c = 3.57744574876 (scipy, another
    // formulation); the paper prints Δ_c ≈ 2.52 and r_c ≈ 0.58 ℓ_p.
    assert!(
        (o.delta_c / 2.51960731518 - 1.0).abs() < 1e-6,
        "Δ_c = {}",
        o.delta_c
    );
    assert!(
        (o.rho_c / 0.5724518122 - 1.0).abs() < 1e-6,
        "ρ_c = {}",
        o.rho_c
    );
    assert!(
        (o.force_c / 3.57744574876 - 1.0).abs() < 1e-6,
        "F_c = {}",
        o.force_c
    );
    assert!((o.delta_c - 2.52).abs() < 0.005);
}

#[test]
fn compressive_annulus_matches_the_independent_computation() {
    let m = MembraneShell::default();
    let s4 = m.solve_depth(4.0, None).expect("converges");
    let s10 = m.solve_depth(10.0, Some(&s4)).expect("converges");
    for (s, (r1, r2)) in [
        (s4, (0.4659260573, 1.2387546642)),
        (s10, (0.6517701673, 2.5105235547)),
    ] {
        let (a, b) = s.compressive_zone().expect("compressed");
        assert!(
            (a / r1 - 1.0).abs() < 1e-6 && (b / r2 - 1.0).abs() < 1e-6,
            "[{a}, {b}]"
        );
    }
}

/// Stresses and deflection at given radii against the scipy profiles
/// (`bench/ref_axisym_profile.jsonl`, same computation as above).
#[test]
fn profiles_match_the_independent_computation() {
    let text = include_str!("../../../bench/ref_axisym_profile.jsonl");
    let m = MembraneShell::default();
    let mut checked = 0;
    let mut cache: Option<shellindent_theory::membrane::MembraneSolution> = None;
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let v: serde_json::Value = serde_json::from_str(line).expect("valid JSON line");
        let get = |k: &str| v[k].as_f64().expect("number");
        let delta = get("Delta");
        if cache.as_ref().map(|s| s.delta != delta).unwrap_or(true) {
            cache = Some(m.solve_depth(delta, cache.as_ref()).expect("converges"));
        }
        let s = cache.as_ref().expect("solved");
        let st = s.state(get("rho"));
        for (got, want, what) in [
            (st[0], get("Z"), "Z"),
            (st[2], get("Psi"), "Ψ"),
            (st[3], get("sigma_rr"), "σ_rr"),
            (st[4], get("sigma_tt"), "σ_θθ"),
        ] {
            assert!(
                (got - want).abs() < 1e-6 * (1.0 + want.abs()),
                "Δ = {delta}, ρ = {}: {what} = {got} vs {want}",
                get("rho")
            );
        }
        checked += 1;
    }
    assert!(checked >= 9, "{checked} points");
}
