//! Linear stability of the indented shell with bending (`shellindent_theory::stability`).
//!
//! The independent check: the dense Chebyshev eigenvalue method and the coupled
//! boundary-value problem (base state and mode solved together by `shellindent-bvp`, F and
//! Δ unknown) give the same neutral depth; the BVP's mode satisfies the linear equations
//! written in ρ (a separate transcription of (L1), (L2) from the one that was solved).

use shellindent_theory::bending::BendingShell;
use shellindent_theory::stability::{self, base, chebyshev};
use shellindent_theory::{Model, TheoryError};

/// Dense and BVP neutral depths at (τ, m), the BVP seeded 2 % off in Δ and F.
fn check_pair(tau: f64, m: f64, delta_guess: f64) {
    let b = stability::base_state(tau, 2.45).expect("solves");
    let b = base::solve_from(&b, tau, delta_guess, 1e-9).expect("solves");
    let (dense, _, _) = chebyshev::dense_neutral(&b, m, stability::DENSE_N, 1.01).expect("solves");
    let bvp = stability::neutral_bvp(&b, m, 1.02).expect("solves");
    let rel = (bvp.delta / dense - 1.0).abs();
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
    // A mode needs compression: the neutral depth lies beyond the hoop-stress onset.
    let (hoop, _) = stability::hoop_onset(&b).expect("solves");
    assert!(
        dense > hoop,
        "tau {tau}, m {m}: Delta_n = {dense} not beyond the hoop onset {hoop}"
    );
}

#[test]
fn dense_and_bvp_agree_tau_52_5_m_10() {
    check_pair(52.5, 10.0, 3.75);
}

#[test]
fn dense_and_bvp_agree_tau_30_m_6() {
    check_pair(30.0, 6.0, 4.6);
}

#[test]
fn dense_and_bvp_agree_tau_100_m_14() {
    check_pair(100.0, 14.0, 3.2);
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
}
