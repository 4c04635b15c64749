//! The axisymmetric membrane model against independent truth: a scipy `solve_bvp`
//! computation with another formulation (`bench/ref_axisym.py`, variable ρ^{1/3}, a core
//! condition at small ρ₀ and the exact far field; its numbers in `bench/REFERENCE.md`,
//! converged to ~1e-10).

mod reference;

use serde_json::Value;
use shellindent_theory::membrane::MembraneShell;
use shellindent_theory::Model;

/// Relative distance.
fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

/// F(Δ) at the depths of the reference (`F` of `bench/ref_axisym_default.json`).
/// Measured at the default tol 1e-6: worst relative error 1.0e-9 (Δ = 1).
#[test]
fn force_matches_the_independent_computation() {
    let r = axisym();
    let mut forces: Vec<(f64, f64)> = r["F"]
        .as_object()
        .expect("F is a table")
        .iter()
        .map(|(k, v)| (k.parse().expect("a depth"), v.as_f64().expect("a force")))
        .collect();
    forces.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert_eq!(forces.len(), 5);
    let m = MembraneShell::default();
    let mut prev = None;
    let mut worst: f64 = 0.0;
    for (delta, force) in forces {
        let s = m.solve_depth(delta, prev.as_ref()).expect("converges");
        let e = rel(s.force, force);
        eprintln!("Δ = {delta}: F = {} vs {force}, rel {e:.2e}", s.force);
        worst = worst.max(e);
        prev = Some(s);
    }
    assert!(worst < TOL_F, "worst relative error of F {worst:e}");
}

/// 3× the worst measured relative error of F at tol 1e-6 (see above).
const TOL_F: f64 = 3.0 * TOL_F_MEASURED;
const TOL_F_MEASURED: f64 = 1.0e-9;

/// Δ_c, ρ_c, F_c against the reference (the paper prints Δ_c ≈ 2.52 and r_c ≈ 0.58 ℓ_p).
/// Measured: relative errors 1.1e-9 (Δ_c), 3.0e-8 (ρ_c), 1.3e-9 (F_c); bounds 3× those, ρ_c's
/// at 1e-7 (a minimum's place is conditioned like the square root of its value's error:
/// before the solver went on with Newton instead of refining from unconverged iterates, the
/// meshes were finer than the tolerance asked and ρ_c came out at 6.3e-9).
#[test]
fn onset_matches_the_independent_computation() {
    let r = axisym();
    let o = MembraneShell::default().onset(1e-10).expect("converges");
    let errs = [
        rel(o.delta_c, reference::num(&r, "Delta_c")),
        rel(o.rho_c, reference::num(&r, "rho_c")),
        rel(o.force_c, reference::num(&r, "F_c")),
    ];
    eprintln!("onset: rel errors Δ_c, ρ_c, F_c = {errs:?}");
    assert!(errs[0] < 5e-9, "Δ_c = {}: {errs:?}", o.delta_c);
    assert!(errs[1] < 1e-7 && errs[2] < 4e-9, "{errs:?}");
    assert!((o.delta_c - 2.52).abs() < 0.005);
}

/// The ends of the compressive annulus at Δ = 4 and 10 (`annulus_4`, `annulus_10`), and the
/// minimum hoop stress with where it sits (`min_sigma_tt_4`, `min_sigma_tt_10`: ρ, σ_θθ).
/// Measured relative errors: ends 1.5e-9, minimum 5.4e-9, its place 7.4e-8 (a minimum's
/// place is conditioned like the square root of its value's error); bounds 3× those. (Ends
/// 9.9e-10 and minimum 1.7e-9 when the solver still refined from unconverged iterates.)
#[test]
fn compressive_annulus_matches_the_independent_computation() {
    let r = axisym();
    let m = MembraneShell::default();
    let s4 = m.solve_depth(4.0, None).expect("converges");
    let s10 = m.solve_depth(10.0, Some(&s4)).expect("converges");
    let mut worst = [0.0f64; 3];
    for (s, tag) in [(s4, "4"), (s10, "10")] {
        let (r1, r2) = pair(&r, &format!("annulus_{tag}"));
        let (rho_min, hoop_min) = pair(&r, &format!("min_sigma_tt_{tag}"));
        let (a, b) = s.compressive_zone().expect("compressed");
        let (h, at) = s.hoop_minimum();
        let errs = [rel(a, r1), rel(b, r2), rel(h, hoop_min), rel(at, rho_min)];
        eprintln!("Δ = {tag}: annulus [{a}, {b}], min σ_θθ {h} at {at}: rel errors {errs:?}");
        worst[0] = worst[0].max(errs[0]).max(errs[1]);
        worst[1] = worst[1].max(errs[2]);
        worst[2] = worst[2].max(errs[3]);
    }
    assert!(
        worst[0] < 4.5e-9 && worst[1] < 1.6e-8 && worst[2] < 2.2e-7,
        "worst relative errors (ends, minimum, its place) {worst:?}"
    );
}

/// Stresses and deflection at given radii against the scipy profiles
/// (`bench/ref_axisym_profile.jsonl`, same computation as above).
#[test]
fn profiles_match_the_independent_computation() {
    let m = MembraneShell::default();
    let mut checked = 0;
    let mut worst: f64 = 0.0;
    let mut cache: Option<shellindent_theory::membrane::MembraneSolution> = None;
    for v in reference::lines("ref_axisym_profile.jsonl") {
        let get = |k: &str| reference::num(&v, k);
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
            let e = (got - want).abs() / (1.0 + want.abs());
            worst = worst.max(e);
            assert!(
                e < TOL_PROFILE,
                "Δ = {delta}, ρ = {}: {what} = {got} vs {want}",
                get("rho")
            );
        }
        checked += 1;
    }
    eprintln!("profiles: worst error {worst:.2e} over {checked} points");
    assert!(checked >= 9, "{checked} points");
}

/// 3× the worst measured error of the profiles at tol 1e-6 (1.0e-8, relative to 1 + |value|).
const TOL_PROFILE: f64 = 3.0 * TOL_PROFILE_MEASURED;
const TOL_PROFILE_MEASURED: f64 = 1.0e-8;

/// Convergence study: the error of F(Δ = 4) against the reference as the solver tolerance
/// is tightened from 1e-3 to 1e-6 falls like a power of tol; the observed exponent
/// (least squares in log–log) is asserted. The fast check of the default run is
/// `force_matches_the_independent_computation`.
#[test]
#[ignore = "convergence study (run with --ignored --nocapture)"]
fn force_error_falls_with_the_tolerance_at_the_observed_order() {
    let want = reference::num(&axisym()["F"], "4");
    let tols = [1e-3, 1e-4, 1e-5, 1e-6];
    let mut pts = vec![];
    for tol in tols {
        let m = MembraneShell {
            tol,
            ..MembraneShell::default()
        };
        let s = m.solve_depth(4.0, None).expect("converges");
        let e = rel(s.force, want);
        eprintln!(
            "tol {tol:.0e}: F = {}, rel error {e:.3e}, nodes {}",
            s.force, s.bvp.stats.nodes
        );
        pts.push((tol.ln(), e.ln()));
    }
    let n = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mx, my) = (sx / n, sy / n);
    let slope = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / pts.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    eprintln!("observed order of the error in tol: {slope:.3}");
    assert!(
        (ORDER_MEASURED - 0.25..ORDER_MEASURED + 0.25).contains(&slope),
        "order {slope}"
    );
}

/// The exponent measured by the study above: 1.153 (errors 1.5e-6, 5.7e-7, 2.0e-8, 6.7e-10
/// at tol 1e-3 … 1e-6).
const ORDER_MEASURED: f64 = 1.15;

/// `bench/ref_axisym_default.json`: the axisymmetric membrane shell (`bench/ref_axisym.py`,
/// tol 1e-8; REFERENCE.md section B, trusted to ~1e-10).
fn axisym() -> Value {
    serde_json::from_str(&reference::read("ref_axisym_default.json")).expect("valid JSON")
}

/// A pair `[a, b]` of a reference record.
fn pair(v: &Value, key: &str) -> (f64, f64) {
    let a = &v[key];
    match (a[0].as_f64(), a[1].as_f64()) {
        (Some(x), Some(y)) => (x, y),
        _ => panic!("reference field {key:?} is not a pair of numbers"),
    }
}
