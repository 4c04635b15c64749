//! The tabulated force curve against direct solves of the theory at points between the
//! nodes (in Δ and in τ), against its closed-form limits, and its derivatives against
//! finite differences.

mod common;

use shellindent_theory::asymptotics::Constants;
use shellindent_theory::bending::{linear_stiffness, BendingShell};
use shellindent_theory::membrane::MembraneShell;
use shellindent_theory::model::{Model, ModelSolution};
use shellindent_theory::tension_field::TensionField;

#[test]
fn bending_branch_matches_direct_solves_between_the_nodes() {
    let m = common::model();
    // τ = 52.5 lies between the tables at ln τ = 3.75 and 4.0; the depths between nodes.
    let tau = 52.5;
    let shell = BendingShell::new(tau, 0.3)
        .and_then(|s| s.with_tol(1e-9))
        .expect("valid");
    let mut prev = None;
    let mut worst: f64 = 0.0;
    for delta in [0.0137, 0.31, 1.7, 2.45] {
        let s = shell.solve_depth(delta, prev.as_ref()).expect("solves");
        let k = m.stiffness(delta.ln(), Some(tau.ln())).expect("in range");
        let rel = (k.y.exp() / (s.force() / delta) - 1.0).abs();
        worst = worst.max(rel);
        prev = Some(s);
    }
    // The tables' own (skip-one, ≈ 16× pessimistic) estimate must bound the true error.
    assert!(
        worst < 1e-5 && worst <= m.interpolation_error(),
        "largest relative error {worst:.3e}, estimate {:.3e}",
        m.interpolation_error()
    );
}

#[test]
fn wrinkled_and_membrane_branches_match_direct_solves() {
    let m = common::model();
    let tf = TensionField::default();
    let mut prev = None;
    for delta in [3.1, 17.3, 240.0] {
        let s = tf.solve_depth(delta, prev.as_ref()).expect("solves");
        let k = m.stiffness(delta.ln(), None).expect("in range");
        let rel = (k.y.exp() / (s.force() / delta) - 1.0).abs();
        assert!(rel < 2e-5, "tension field at Δ = {delta}: {rel:.3e}");
        prev = Some(s);
    }
    let mb = MembraneShell::default();
    for delta in [0.37, 1.9] {
        let s = mb.solve_depth(delta, None).expect("solves");
        let k = m.stiffness(delta.ln(), None).expect("in range");
        let rel = (k.y.exp() / (s.force() / delta) - 1.0).abs();
        assert!(rel < 2e-5, "membrane at Δ = {delta}: {rel:.3e}");
    }
}

#[test]
fn limits_are_the_linear_stiffness_and_the_isometry() {
    let m = common::model();
    // Δ → 0: K → π s/artanh s (bending module doc; an independent closed form).
    for tau in [10.0, 52.5, 300.0] {
        let kk = m
            .stiffness(1e-5f64.ln(), Some(f64::ln(tau)))
            .expect("in range");
        assert!(
            (kk.y.exp() / linear_stiffness(tau) - 1.0).abs() < 1e-5,
            "τ = {tau}: K = {} vs {}",
            kk.y.exp(),
            linear_stiffness(tau)
        );
        assert_eq!(kk.regime.name(), "linear");
    }
    // Δ → ∞: K → 1.99 (main text eq. FTforcelaw), from below, the gap falling with Δ.
    let c = Constants::compute().stiffness;
    let gap = |d: f64| c - m.stiffness(f64::ln(d), None).expect("in range").y.exp();
    assert!(gap(100.0) > gap(900.0) && gap(900.0) > 0.0);
    assert!(gap(900.0) / c < 0.01, "K(900) is {} below 1.99", gap(900.0));
}

#[test]
fn derivatives_match_finite_differences() {
    let m = common::model();
    for (d, v) in [
        (0.7, Some(52.5f64.ln())),
        (5.0, Some(52.5f64.ln())),
        (5.0, None),
        (1.3, None),
    ] {
        let u = f64::ln(d);
        let k = m.stiffness(u, v).expect("in range");
        let h = 1e-5;
        let du =
            (m.stiffness(u + h, v).expect("").y - m.stiffness(u - h, v).expect("").y) / (2.0 * h);
        assert!((k.y_u - du).abs() < 1e-6, "Δ = {d}: y_u {} vs {du}", k.y_u);
        if let Some(v) = v {
            let dv = (m.stiffness(u, Some(v + h)).expect("").y
                - m.stiffness(u, Some(v - h)).expect("").y)
                / (2.0 * h);
            assert!((k.y_v - dv).abs() < 1e-6, "Δ = {d}: y_v {} vs {dv}", k.y_v);
        }
    }
}

#[test]
fn the_continuous_join_is_continuous() {
    let m = common::model();
    let uj = m.delta_j().ln();
    let v = Some(52.5f64.ln());
    let below = m.stiffness(uj - 1e-9, v).expect("").y;
    let above = m.stiffness(uj + 1e-9, v).expect("").y;
    assert!((below - above).abs() < 1e-7, "jump {}", above - below);
}
