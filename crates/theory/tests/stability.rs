//! Linear stability of the indented shell with bending (`shellindent_theory::stability`).
//!
//! The independent checks of the production (banded) method: the dense Chebyshev
//! eigenvalue method (a different discretization on a different domain, with a dense QZ
//! solve) and the coupled boundary-value problem (base state and mode solved together by
//! `shellindent-bvp`, F and Δ unknown) give the same neutral depth; the BVP's mode satisfies
//! the linear equations written in ρ (a separate transcription of (L1), (L2)).
//! Slow studies (more pairs, the approach to the membrane limit) are `#[ignore]`d.

use shellindent_theory::bending::BendingShell;
use shellindent_theory::stability::{self, base, chebyshev};
use shellindent_theory::{Model, TheoryError};

/// The base state at (τ, Δ).
fn state(tau: f64, delta: f64) -> base::BaseState {
    stability::base_state(tau, delta).expect("solves")
}

/// Banded and dense neutral depths at (τ, m) agree to 1e-4 relative (both from a state at
/// `delta_guess`), and Δ_n lies beyond the hoop-stress onset.
fn banded_vs_dense(tau: f64, m: f64, delta_guess: f64) {
    let b = state(tau, delta_guess);
    let banded = stability::neutral_depth(&b, m, None).expect("solves");
    let (dense, _, _) = chebyshev::dense_neutral(&b, m, stability::DENSE_N, 1.01).expect("solves");
    let rel = (banded / dense - 1.0).abs();
    eprintln!("tau {tau}, m {m}: banded {banded:.10}, dense {dense:.10} (rel {rel:.2e})");
    assert!(
        rel < 1e-4,
        "tau {tau}, m {m}: banded {banded}, dense {dense} (rel {rel:.2e})"
    );
    let (hoop, _) = stability::hoop_onset(&b).expect("solves");
    assert!(
        banded > hoop,
        "tau {tau}, m {m}: Delta_n = {banded} not beyond the hoop onset {hoop}"
    );
}

#[test]
fn banded_and_dense_agree_tau_30_m_6() {
    banded_vs_dense(30.0, 6.0, 4.6);
}

#[test]
fn banded_and_dense_agree_tau_52_5_m_10() {
    banded_vs_dense(52.5, 10.0, 3.75);
}

#[test]
fn banded_and_dense_agree_tau_100_m_14() {
    banded_vs_dense(100.0, 14.0, 3.2);
}

/// Dense and BVP neutral depths at (τ, m), the BVP seeded 2 % off in Δ and F; the BVP's mode
/// in the ρ-form equations.
fn dense_vs_bvp(tau: f64, m: f64, delta_guess: f64) {
    let b = state(tau, delta_guess);
    let (dense, _, _) = chebyshev::dense_neutral(&b, m, stability::DENSE_N, 1.01).expect("solves");
    let bvp = stability::neutral_bvp(&b, m, 1.02).expect("solves");
    let rel = (bvp.delta / dense - 1.0).abs();
    eprintln!(
        "tau {tau}, m {m}: bvp {:.10}, dense {dense:.10} (rel {rel:.2e})",
        bvp.delta
    );
    assert!(
        rel < 1e-4,
        "tau {tau}, m {m}: dense {dense}, bvp {} (rel {rel:.2e})",
        bvp.delta
    );
    let res = bvp.linear_residual();
    assert!(
        res < 1e-5,
        "tau {tau}, m {m}: residual of the mode in the rho-form equations {res:.2e}"
    );
}

#[test]
fn dense_and_bvp_agree_tau_52_5_m_10() {
    dense_vs_bvp(52.5, 10.0, 3.75);
}

#[test]
#[ignore = "slow (about a minute): run with --ignored"]
fn dense_and_bvp_agree_tau_30_m_6() {
    dense_vs_bvp(30.0, 6.0, 4.6);
}

#[test]
#[ignore = "slow (about a minute): run with --ignored"]
fn dense_and_bvp_agree_tau_100_m_14() {
    dense_vs_bvp(100.0, 14.0, 3.2);
}

/// The onset: the continuous minimum lies below both integer neighbours, which differ from
/// each other (no stale value), and everything lies beyond the hoop-stress onset.
#[test]
fn onset_is_the_minimum_of_the_neutral_curve() {
    let o = stability::onset(52.5).expect("solves");
    let pts = stability::neutral_curve(&o, &[o.m_c - 1, o.m_c, o.m_c + 1]).expect("solves");
    let (dm, d0, dp) = (pts[0].1, pts[1].1, pts[2].1);
    assert!((d0 / o.delta_c - 1.0).abs() < 1e-8, "{d0} vs {}", o.delta_c);
    assert!(d0 < dm && d0 < dp, "{pts:?}");
    assert!((dm - d0).abs() > 1e-6 && (dp - d0).abs() > 1e-6, "{pts:?}");
    assert!(o.delta_c_continuous <= o.delta_c + 1e-12, "{o:?}");
    assert!(o.hoop_onset < o.delta_c_continuous);
    assert!((o.m_c_continuous - o.m_c as f64).abs() <= 1.0);
}

/// Far-field truncation for small m: the mode has an algebraic tail (w ~ ρ^{−m}), and the
/// far-field conditions neglect O(ρ^{−2}) relative terms of it, so the error of Δ_n in the
/// cut radius R is algebraic, estimated as R^{−2m−2} (module documentation). Cutting the
/// window at R = 5.66, 8, 11.3 against R = 16 (m = 2, τ = 52.5, Δ_n ≈ 14.84, base state
/// solved to its default ρ∞ ≈ 20), the errors fall monotonically and the observed order
/// between the first two is 2m + 2 = 6 within ±1 (measured 5.84).
#[test]
fn far_field_truncation_converges_m_2() {
    let tau = 52.5;
    let m = 2.0;
    let b0 = state(tau, 6.0);
    let guess = stability::neutral_depth(&b0, m, None).expect("solves");
    let b = stability::base_state(tau, guess).expect("solves");
    let rs = [5.66, 8.0, 11.31, 16.0];
    let d: Vec<f64> = rs
        .iter()
        .map(|&r| stability::neutral_depth(&b, m, Some(r)).expect("solves"))
        .collect();
    let e: Vec<f64> = (0..3).map(|k| (d[k] - d[3]).abs()).collect();
    let order = (e[0] / e[1]).ln() / (rs[1] / rs[0]).ln();
    eprintln!("Delta_n(m = 2) at R = {rs:?}: {d:?}; errors {e:?}; order {order:.2}");
    assert!(
        (order - (2.0 * m + 2.0)).abs() < 1.0,
        "observed order {order:.2} ({e:?})"
    );
    assert!(e[0] > e[1] && e[1] > e[2], "{e:?}");
}

/// The base state carried by the stability module is the bending model's: F(Δ) agrees.
#[test]
fn base_state_matches_bending_model() {
    let tau = 52.5;
    let b = stability::base_state(tau, 3.0).expect("solves");
    let f = BendingShell::new(tau, 0.3)
        .expect("solves")
        .with_tol(1e-9)
        .expect("solves")
        .solve_depth(3.0, None)
        .expect("solves")
        .force;
    assert!((b.force / f - 1.0).abs() < 1e-7, "{} vs {f}", b.force);
}

/// The dense eigenvalue converges spectrally in N (smooth coefficients on the mapped domain).
#[test]
fn dense_converges_in_n() {
    let b = stability::base_state(52.5, 3.0).expect("solves");
    let l: Vec<f64> = [100, 140, 180]
        .iter()
        .map(|&n| chebyshev::dense_eigen(&b, 5.0, n).expect("solves").lambda)
        .collect();
    let (e1, e2) = ((l[0] - l[2]).abs(), (l[1] - l[2]).abs());
    assert!(e2 < 1e-6 * l[2].abs().max(1.0), "{l:?}");
    assert!(e2 <= e1, "{l:?}");
}

/// The banded Δ_n converges at fourth order in the mesh step (Simpson collocation).
#[test]
fn banded_converges_at_fourth_order() {
    let b = state(52.5, 3.8);
    let d: Vec<f64> = [1.4, 0.7, 0.35]
        .iter()
        .map(|&h| stability::neutral_depth_with_step(&b, 10.0, h).expect("solves"))
        .collect();
    let order = ((d[0] - d[1]) / (d[1] - d[2])).abs().log2();
    assert!((3.3..4.7).contains(&order), "order {order:.2}: {d:?}");
}

#[test]
fn bad_input_names_the_range() {
    for t in [4.0, 3.0, f64::NAN, -1.0] {
        match stability::onset(t) {
            Err(TheoryError::OutOfRange { name, range, .. }) => {
                assert_eq!(name, "tau");
                assert_eq!(range, "(4, 1e6]");
            }
            other => panic!("tau = {t}: {other:?}"),
        }
    }
    let b = stability::base_state(52.5, 3.0).expect("solves");
    match stability::neutral_bvp(&b, 1.5, 1.0) {
        Err(TheoryError::OutOfRange { name, .. }) => assert_eq!(name, "m"),
        other => panic!("{other:?}"),
    }
    match stability::neutral_depth(&b, 1.0, None) {
        Err(TheoryError::OutOfRange { name, .. }) => assert_eq!(name, "m"),
        other => panic!("{other:?}"),
    }
}

/// The approach to the membrane limit up to τ = 10⁵ (item 4), against the scaling argument
/// of the module documentation: a mode of wavenumber k = m/ρ held by the quadratic rise of
/// the hoop tension beyond its compressive dip pays τ⁻²k² for bending and √(σ_rr q₂)/k for
/// the confinement, so k ~ τ^{2/3} and the compression needed, Δ_c − Δ* ~ τ^{−2/3}; the
/// hoop deficit Δ* − Δ_hoop of the axisymmetric state goes like 1/τ (bending boundary layer).
/// The local exponents over 10³ → 10⁴ → 10⁵ must lie within 0.03 (the last decade) and
/// 0.05 (the first) of −2/3, 2/3 and −1, and Δ_c must approach Δ* from above, the hoop
/// onset from below. (The base states at τ ≥ 10⁴ needed the moment scaled by τ², and the
/// mode window widened like τ^{1/4}: before, τ = 10⁴ failed.)
#[test]
fn membrane_limit_exponents_to_tau_1e5() {
    let dstar = 2.5196073;
    let o: Vec<stability::StabilityOnset> = [1e3, 1e4, 1e5]
        .iter()
        .map(|&t| stability::onset(t).expect("solves"))
        .collect();
    for w in o.windows(2) {
        let lr = (w[1].tau / w[0].tau).ln();
        let ex = ((w[1].delta_c_continuous - dstar) / (w[0].delta_c_continuous - dstar)).ln() / lr;
        let em = (w[1].m_c_continuous / w[0].m_c_continuous).ln() / lr;
        let eh = ((dstar - w[1].hoop_onset) / (dstar - w[0].hoop_onset)).ln() / lr;
        let tol = if w[0].tau >= 1e4 { 0.03 } else { 0.05 };
        assert!(
            (ex + 2.0 / 3.0).abs() < tol && (em - 2.0 / 3.0).abs() < tol && (eh + 1.0).abs() < tol,
            "tau {} -> {}: exponents {ex} {em} {eh}",
            w[0].tau,
            w[1].tau
        );
    }
    for x in &o {
        assert!(x.delta_c > dstar && x.hoop_onset < dstar, "{x:?}");
    }
}

/// The approach to the membrane limit (item 4): over τ = 10³ … 10⁴, Δ_c decreases towards
/// the membrane onset Δ* = 2.5196073 from above, the hoop-stress onset increases towards it
/// from below, and m_c grows.
#[test]
#[ignore = "slow (minutes): run with --ignored"]
fn membrane_limit_from_above() {
    let mut prev: Option<stability::StabilityOnset> = None;
    for tau in [1e3, 2e3, 4e3, 1e4] {
        let o = stability::onset_from(tau, prev.as_ref()).expect("solves");
        assert!(o.delta_c > 2.5196073 && o.hoop_onset < 2.5196073, "{o:?}");
        if let Some(p) = &prev {
            assert!(o.delta_c < p.delta_c && o.hoop_onset > p.hoop_onset);
            assert!(o.m_c_continuous > p.m_c_continuous);
        }
        prev = Some(o);
    }
}
