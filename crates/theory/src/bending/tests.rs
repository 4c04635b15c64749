//! Tests of the bending model against independent truth: the Hankel-transform linear
//! stiffness, truncation independence, the membrane limit (scipy reference), mirror buckling.

use super::*;
use crate::continuation::Sweep;
use shellindent_bvp::BvpProblem;

/// The membrane shell (τ = ∞) of the independent scipy computation
/// (`bench/ref_axisym_default.json`, `bench/ref_axisym.py`; REFERENCE.md section B, trusted
/// to ~1e-10): F(Δ = 4), the minimum hoop stress at Δ = 4 and where (σ, ρ), Δ_c and ρ_c.
struct MembraneReference {
    f4: f64,
    min_hoop4: (f64, f64),
    delta_c: f64,
    rho_c: f64,
}

fn membrane_reference() -> MembraneReference {
    let v: serde_json::Value =
        serde_json::from_str(include_str!("../../../../bench/ref_axisym_default.json"))
            .expect("valid JSON");
    let num = |x: &serde_json::Value| x.as_f64().expect("a number");
    MembraneReference {
        f4: num(&v["F"]["4"]),
        min_hoop4: (num(&v["min_sigma_tt_4"][1]), num(&v["min_sigma_tt_4"][0])),
        delta_c: num(&v["Delta_c"]),
        rho_c: num(&v["rho_c"]),
    }
}

fn shell(tau: f64) -> BendingShell {
    BendingShell::new(tau, 0.3).expect("valid parameters")
}

/// The shell at τ solved to `tol`.
fn shell_tol(tau: f64, tol: f64) -> BendingShell {
    shell(tau).with_tol(tol).expect("valid tolerance")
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
/// τ < 4 (arctan) branch: F/Δ at Δ = 1e-3 within 2e-3 (the O(Δ) nonlinear correction,
/// measured up to 6.6e-4 at τ = 378), and, with that correction removed by Richardson
/// extrapolation from Δ = 1e-4 and 2e-4, within 2e-6 (measured up to 8.8e-7 at τ = 378;
/// there the residual control is effectively absolute, hence tol = 1e-10).
#[test]
fn linear_stiffness_matches_hankel_transform() {
    for &tau in &[0.5, 2.0, 5.0, 10.0, 52.5, 378.0] {
        let (sh, fine) = (shell_tol(tau, 1e-8), shell_tol(tau, 1e-10));
        let k = linear_stiffness(tau);
        let s0 = sh.solve_depth(1e-3, None).expect("converges");
        let s1 = fine.solve_depth(1e-4, Some(&s0)).expect("converges");
        let s2 = fine.solve_depth(2e-4, Some(&s1)).expect("converges");
        let raw = s0.stiffness() / k - 1.0;
        let extrap = (2.0 * s1.stiffness() - s2.stiffness()) / k - 1.0;
        eprintln!(
            "tau {tau}: F/Delta(1e-3) = {:.10}, formula {k:.10}, rel {raw:.3e}; Richardson(1e-4, 2e-4) rel {extrap:.3e}",
            s0.stiffness()
        );
        assert!(raw.abs() < 2e-3, "tau {tau}: rel error {raw:e}");
        assert!(
            extrap.abs() < 2e-6,
            "tau {tau}: extrapolated rel error {extrap:e}"
        );
    }
}

/// Doubling the truncation radius changes F by < 1e-12 relative (the far-field conditions
/// make the truncation error ~exp(−2μρ∞), below round-off at the default ρ∞; measured: no
/// change in the 12 digits printed, at every τ and Δ here).
#[test]
fn truncation_radius_is_invisible() {
    for &tau in &[5.0, 52.5] {
        let base = shell_tol(tau, 1e-8);
        let mut prev: Option<BendingSolution> = None;
        let mut prev_wide: Option<BendingSolution> = None;
        for &d in &[1.0, 4.0, 20.0] {
            let s1 = base.solve_depth(d, prev.as_ref()).expect("converges");
            // The wide solve follows its own continuation path, so its mesh is its own.
            let wide = base
                .clone()
                .with_rho_inf(2.0 * s1.rho_inf)
                .expect("valid radius");
            let s2 = wide.solve_depth(d, prev_wide.as_ref()).expect("converges");
            let rel = (s2.force / s1.force - 1.0).abs();
            eprintln!(
                "tau {tau} Delta {d}: rho_inf {:.2} F = {:.12}, rho_inf {:.2} F = {:.12}, rel {rel:.2e}",
                s1.rho_inf, s1.force, s2.rho_inf, s2.force
            );
            assert!(rel < 1e-12, "tau {tau}, Delta {d}: rel change {rel:e}");
            // The far field really is reached: Z(ρ∞) and Z'(ρ∞) vanish.
            let p = &s1.profile;
            let n = p.z.len() - 1;
            assert!(p.z[n].abs() < 1e-8 * d && p.slope[n].abs() < 1e-8 * d);
            prev = Some(s1);
            prev_wide = Some(s2);
        }
    }
}

/// As τ → ∞, F(Δ = 4) approaches the membrane value, monotonically.
#[test]
fn large_tau_approaches_membrane() {
    let r = membrane_reference();
    let (membrane_f4, membrane_min_hoop4) = (r.f4, r.min_hoop4);
    let mut prev: Option<BendingSolution> = None;
    let mut diffs = vec![];
    let mut hoop = vec![];
    for &tau in &[100.0, 300.0, 1000.0, 3000.0] {
        let s = shell_tol(tau, 1e-7)
            .solve_depth(4.0, prev.as_ref())
            .expect("converges");
        let diff = s.force - membrane_f4;
        let dh = (s.min_hoop_stress - membrane_min_hoop4.0).abs()
            + (s.min_hoop_at - membrane_min_hoop4.1).abs();
        eprintln!(
            "tau {tau}: F(4) = {:.8}, F - F_membrane = {diff:.3e}; min sigma_tt {:.6} at {:.5}; nodes {}",
            s.force, s.min_hoop_stress, s.min_hoop_at, s.stats.nodes
        );
        diffs.push(diff);
        hoop.push(dh);
        prev = Some(s);
    }
    for w in hoop.windows(2) {
        assert!(
            w[1] < w[0],
            "min hoop stress must approach the membrane's: {hoop:?}"
        );
    }
    for w in diffs.windows(2) {
        assert!(w[1].abs() < 0.5 * w[0].abs(), "{diffs:?}");
    }
    assert!(
        diffs.iter().all(|&d| d > 0.0),
        "bending stiffens: {diffs:?}"
    );
    // The approach is like 1/τ: measured exponent 1.008 over τ = 100 … 3000
    // (F − F_membrane = 4.38e-2, 1.43e-2, 4.27e-3, 1.42e-3).
    let order = (diffs[0] / diffs[3]).ln() / 30f64.ln();
    eprintln!("F - F_membrane ~ tau^(-{order:.3})");
    assert!((0.9..1.1).contains(&order), "order {order}: {diffs:?}");
    // Measured 2.2e-4 at τ = 3000.
    assert!(diffs[3] / membrane_f4 < 5e-4, "{diffs:?}");
}

/// Mirror buckling: F/Δ → π as Δ → ∞ (the trend, not the value). Prints the table.
#[test]
#[ignore = "slow: a sweep to Delta = 100 (run with --ignored --nocapture)"]
fn mirror_buckling_trend() {
    for &tau in &[52.5, 378.0] {
        let sh = shell(tau);
        let deltas = [5.0, 10.0, 20.0, 50.0, 100.0];
        let Sweep {
            solutions: sols,
            failure,
        } = sh.sweep(&deltas);
        assert!(failure.is_none(), "tau {tau}: {failure:?}");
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

#[test]
fn bad_input_is_a_typed_error() {
    let out_of_range = |r: Result<BendingShell, TheoryError>, what: &str| match r {
        Err(TheoryError::OutOfRange { name, .. }) => assert!(name.contains(what), "{name}"),
        other => panic!("expected OutOfRange for {what}, got {other:?}"),
    };
    for tau in [0.0, f64::NAN, -1.0] {
        out_of_range(BendingShell::new(tau, 0.3), "τ");
    }
    for nu in [0.5, -1.0, f64::NAN] {
        out_of_range(BendingShell::new(10.0, nu), "ν");
    }
    let sh = shell(10.0);
    for d in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            sh.solve_depth(d, None),
            Err(TheoryError::OutOfRange { name, .. }) if name.contains("depth")
        ));
        assert!(matches!(
            sh.solve_force(d, None),
            Err(TheoryError::OutOfRange { name, .. }) if name.contains("force")
        ));
    }
    for tol in [0.0, 1e-13, 0.1, f64::NAN] {
        out_of_range(sh.clone().with_tol(tol), "tol");
    }
    assert!(matches!(
        sh.clone().with_rho_inf(0.1),
        Err(TheoryError::NotApplicable(_))
    ));
    let msg = BendingShell::new(10.0, 0.7)
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(msg.contains("0.7") && msg.contains("(-1, 0.5)"), "{msg}");
}

/// A solve that cannot converge is an error value with status and statistics, not a panic.
#[test]
fn failure_is_reported_not_panicked() {
    let sh = shell_tol(52.5, 1e-8);
    let control = Control::Depth(4.0);
    match sh.attempt(control, None, 300) {
        Err(TheoryError::NotConverged {
            status,
            nodes,
            rounds,
            message,
            ..
        }) => {
            assert_eq!(status, Status::TooManyNodes, "{message}");
            assert!(nodes > 0 && rounds > 0);
        }
        other => panic!("expected NotConverged, got {:?}", other.map(|s| s.force)),
    }
}

/// The analytic Jacobian of the right-hand side agrees with central differences.
#[test]
fn rhs_jacobian_matches_differences() {
    for control in [Control::Depth(2.0), Control::Force(3.0)] {
        let pr = BendingShell::new(20.0, 0.3)
            .expect("valid")
            .problem(control);
        let y = [-0.7, 0.4, -1.3, 0.2, -0.05];
        let p = [2.5];
        for &s in &[-20.0, -3.0, -0.5, 0.3, 2.0] {
            let mut dfdy = [0.0; 25];
            let mut dfdp = [0.0; 5];
            assert!(pr.rhs_jacobian(s, &y, &p, &mut dfdy, &mut dfdp));
            let (mut fp, mut fm) = ([0.0; 5], [0.0; 5]);
            for j in 0..6 {
                let h = 1e-6;
                let (mut yp, mut ym, mut pp, mut pm) = (y, y, p, p);
                if j < 5 {
                    yp[j] += h;
                    ym[j] -= h;
                } else {
                    pp[0] += h;
                    pm[0] -= h;
                }
                pr.rhs(s, &yp, &pp, &mut fp);
                pr.rhs(s, &ym, &pm, &mut fm);
                for i in 0..5 {
                    let fd = (fp[i] - fm[i]) / (2.0 * h);
                    let an = if j < 5 { dfdy[i * 5 + j] } else { dfdp[i] };
                    assert!(
                        (fd - an).abs() <= 1e-6 * (1.0 + an.abs()),
                        "s {s} d f{i}/d y{j}: {an} vs {fd}"
                    );
                }
            }
        }
    }
}

/// Boundary conditions and the radial displacement: Z(0) = −Δ, Z'(0) = 0, u_r(0) = 0
/// automatically for every ν, and ν changes u_r but not F.
#[test]
fn boundary_values_and_poisson_ratio() {
    let d = 3.0;
    let a = BendingShell::new(30.0, 0.0)
        .and_then(|s| s.with_tol(1e-8))
        .expect("valid")
        .solve_depth(d, None)
        .expect("converges");
    let b = BendingShell::new(30.0, 0.45)
        .and_then(|s| s.with_tol(1e-8))
        .expect("valid")
        .solve_depth(d, None)
        .expect("converges");
    assert!((a.force / b.force - 1.0).abs() < 1e-12);
    for sol in [&a, &b] {
        let s = &sol.profile;
        // The first mesh node is the core radius ρ₀ (the ρ = 0 entry is the limit).
        // (there Z' ≈ (c/2)ρ₀ ln(1/ρ₀) ≈ 4e-7 and u_r = O(ρ₀)).
        assert!((s.z[1] + d).abs() < 1e-12 && s.slope[1].abs() < 1e-6);
        assert!(s.u_r[1].abs() < 1e-8 && s.u_r[1].is_finite());
        assert!(s.rho[1] == sol.core_radius());
        // Far field: the exact membrane state Ψ₀ = ρ/2 − F/(2πρ).
        let n = s.rho.len() - 1;
        let r = s.rho[n];
        let a = sol.force / (2.0 * PI);
        assert!((s.sigma_rr[n] - (0.5 - a / (r * r))).abs() < 1e-9);
        assert!((s.sigma_tt[n] - (0.5 + a / (r * r))).abs() < 1e-9);
        assert!(s.z[n].abs() < 1e-9);
        assert!(s
            .z
            .iter()
            .chain(&s.u_r)
            .chain(&s.sigma_tt)
            .all(|v| v.is_finite()));
    }
    let (a, b) = (&a.profile, &b.profile);
    let i = a.rho.iter().position(|&r| r > 1.0).expect("mesh reaches 1");
    assert!((a.u_r[i] - b.u_r[i]).abs() > 1e-3, "nu must change u_r");
    // u_r = ρ(σ_θθ − νσ_rr − Z) by definition; check against the stored profiles.
    let r = b.rho[i];
    assert!((b.u_r[i] - r * (b.sigma_tt[i] - 0.45 * b.sigma_rr[i] - b.z[i])).abs() < 1e-12);
}

/// Prescribing the force returns the depth that produced it.
#[test]
fn force_control_inverts_depth_control() {
    let sh = shell_tol(52.5, 1e-8);
    let by_depth = sh.solve_depth(2.0, None).expect("converges");
    let by_force = sh.solve_force(by_depth.force, None).expect("converges");
    assert!(
        (by_force.delta - 2.0).abs() < 1e-6,
        "Delta = {}",
        by_force.delta
    );
    let again = sh
        .solve_force(1.5 * by_depth.force, Some(&by_depth))
        .expect("converges");
    assert!(again.delta > 2.0);
}

/// The hoop stress turns compressive near Δ_c ≈ 2.52 at large τ (membrane reference
/// Δ_c = 2.5196, ρ_c = 0.5725 in bench/REFERENCE.md); bending delays it slightly.
#[test]
fn hoop_stress_turns_compressive_near_membrane_threshold() {
    let sh = shell_tol(1000.0, 1e-7);
    let below = sh.solve_depth(2.4, None).expect("converges");
    let above = sh.solve_depth(2.7, Some(&below)).expect("converges");
    eprintln!(
        "min hoop: {} at {} (Delta 2.4), {} at {} (Delta 2.7)",
        below.min_hoop_stress, below.min_hoop_at, above.min_hoop_stress, above.min_hoop_at
    );
    assert!(below.min_hoop_stress > 0.0 && above.min_hoop_stress < 0.0);
    assert!((above.min_hoop_at - 0.6).abs() < 0.1);
}
/// The truncation error decays exponentially in ρ∞ (so the test above is not vacuous: a
/// short ρ∞ is visible), about like exp(−2μρ∞), μ = √2 here.
#[test]
fn truncation_error_decays_exponentially() {
    let base = shell_tol(52.5, 1e-8);
    let reference = base.solve_depth(4.0, None).expect("converges");
    let mut errs = vec![];
    for r in [3.0, 4.0, 5.0, 6.0, 8.0] {
        let s = base
            .clone()
            .with_rho_inf(r)
            .and_then(|b| b.solve_depth(4.0, None))
            .expect("converges");
        errs.push((s.force / reference.force - 1.0).abs());
    }
    eprintln!("rho_inf = 3, 4, 5, 6, 8: |F/F_ref - 1| = {errs:?}");
    assert!(errs[0] > 1e-5, "{errs:?}");
    for w in errs.windows(2) {
        assert!(w[1] < 0.1 * w[0], "{errs:?}");
    }
    // The observed decay rate d(−ln err)/dρ∞ over ρ∞ = 3 … 8 against 2μ (measured 3.22 and
    // 2μ = 2.83 at τ = 52.5: the rate approaches 2μ from above as ρ∞ grows).
    let rate = (errs[0] / errs[4]).ln() / 5.0;
    let two_mu = 2.0 * base.slowest_decay_rate();
    eprintln!("observed decay rate {rate:.3}, 2 mu = {two_mu:.3}");
    assert!(
        rate > two_mu && rate < 1.25 * two_mu,
        "rate {rate} vs 2μ = {two_mu}"
    );
}

/// Δ_c(τ) and ρ_c(τ) approach the membrane values (Δ_c = 2.5196, ρ_c = 0.5725, read from
/// bench/ref_axisym_default.json) monotonically as τ grows.
#[test]
fn compression_onset_approaches_membrane_threshold() {
    let r = membrane_reference();
    let (dc_mem, rc_mem) = (r.delta_c, r.rho_c);
    let mut gaps = vec![];
    for &tau in &[100.0, 300.0, 1000.0] {
        let o = shell_tol(tau, 1e-6).onset(1e-10).expect("converges");
        let s = &o.solution;
        eprintln!(
            "tau {tau}: Delta_c = {:.8}, rho_c = {:.8}, min sigma_tt = {:.1e}, gaps {:.3e} {:.3e}",
            s.delta,
            s.min_hoop_at,
            s.min_hoop_stress,
            s.delta - dc_mem,
            s.min_hoop_at - rc_mem
        );
        assert!(s.min_hoop_stress.abs() < 1e-9);
        gaps.push(((s.delta - dc_mem).abs(), (s.min_hoop_at - rc_mem).abs()));
    }
    for w in gaps.windows(2) {
        assert!(w[1].0 < w[0].0, "{gaps:?}");
    }
    // Δ_c approaches the membrane value like 1/τ: measured exponent 0.99 (gaps 2.08e-2,
    // 7.01e-3, 2.11e-3 at τ = 100, 300, 1000).
    let order = (gaps[0].0 / gaps[2].0).log10();
    eprintln!("Delta_c gap ~ tau^(-{order:.3})");
    assert!((0.9..1.1).contains(&order), "order {order}: {gaps:?}");
    // ρ_c approaches like 1/τ²: measured exponent 2.01 (gaps 1.21e-4, 1.32e-5, 1.17e-6).
    let order_rho = (gaps[0].1 / gaps[2].1).log10();
    eprintln!("rho_c gap ~ tau^(-{order_rho:.3})");
    assert!(
        (1.8..2.2).contains(&order_rho),
        "order {order_rho}: {gaps:?}"
    );
    // Measured 2.11e-3 for Δ_c.
    assert!(gaps[2].0 < 4.5e-3 && gaps[2].1 < RHO_C_GAP_1000, "{gaps:?}");
}

/// 3× the measured |ρ_c(τ = 1000) − ρ_c(membrane)| (1.17e-6).
const RHO_C_GAP_1000: f64 = 3.5e-6;
