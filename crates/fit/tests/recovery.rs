//! Exact recovery and identifiability: noiseless curves of the model give back their
//! parameters; curves that cannot fix a parameter are refused with the reason.

mod common;
mod paper_shell;

use common::model;
use paper_shell::{force, NU, P, R, T, Y};
use shellindent_fit::estimator::{fit, FitError, Setup};
use shellindent_fit::measured_curve::Curve;

fn setup(thickness: Option<f64>, offset: bool) -> Setup {
    Setup {
        radius: R,
        poisson: NU,
        thickness,
        fit_pressure: true,
        fit_stretching: true,
        fit_offset: offset,
        pressure: None,
        stretching: None,
        offset: 0.0,
    }
}

#[test]
fn noiseless_curves_return_their_parameters() {
    let m = model();
    // With bending across the onset; membrane limit; with a contact offset of 0.8 mm.
    let depth: Vec<f64> = (1..=30).map(|i| 1.5e-3 * i as f64).collect();
    for (t, bending) in [(Some(T), true), (None, false)] {
        let f: Vec<f64> = depth.iter().map(|&d| force(m, P, Y, d, bending)).collect();
        let c = Curve {
            depth: depth.clone(),
            force: f,
            sigma: None,
        };
        let r = fit(&c, &setup(t, false), m).expect("fits");
        assert!((r.pressure / P - 1.0).abs() < 1e-8, "p {}", r.pressure);
        assert!((r.stretching / Y - 1.0).abs() < 1e-8, "Y {}", r.stretching);
    }
    let d0 = 0.8e-3;
    let shifted: Vec<f64> = depth.iter().map(|d| d + d0).collect();
    let f: Vec<f64> = depth.iter().map(|&d| force(m, P, Y, d, true)).collect();
    let c = Curve {
        depth: shifted,
        force: f,
        sigma: None,
    };
    let r = fit(&c, &setup(Some(T), true), m).expect("fits");
    assert!((r.pressure / P - 1.0).abs() < 1e-7, "p {}", r.pressure);
    assert!((r.stretching / Y - 1.0).abs() < 1e-7, "Y {}", r.stretching);
    assert!((r.offset - d0).abs() < 1e-9, "δ₀ {}", r.offset);
}

#[test]
fn a_linear_curve_cannot_separate_p_from_et() {
    let m = model();
    // Δ ≤ 0.004: all in the linear regime, f = k(τ) pR δ.
    let depth: Vec<f64> = (1..=10).map(|i| 2e-6 * i as f64).collect();
    let f: Vec<f64> = depth.iter().map(|&d| force(m, P, Y, d, true)).collect();
    let c = Curve {
        depth,
        force: f,
        sigma: None,
    };
    match fit(&c, &setup(Some(T), false), m) {
        Err(FitError::NotIdentifiable(msg)) => {
            assert!(msg.contains("linear regime"), "{msg}")
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
}
