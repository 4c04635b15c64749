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

#[test]
fn a_straight_curve_is_refused_in_either_regime_before_any_search() {
    let m = model();
    // Deep in the isometry regime, f = 1.99… pR δ (main text eq. FTforcelaw) fixes p alone;
    // shallow, f = k(τ) pR δ (k = π s/artanh s, s = √(1 − 16/τ²)) fixes k(τ) p alone.
    let isometry = shellindent_fit::shell_theory::isometry_stiffness();
    let tau = paper_shell::tau(P, Y);
    let s = (1.0 - 16.0 / (tau * tau)).sqrt();
    let linear = std::f64::consts::PI * s / s.atanh();
    // The isometry case at p = Y/2000 (τ = 5.5): Δ = δY/(pR²) = 2000 δ/R from 8 to 96 with
    // δ ≤ 0.048 R, inside the shallow-shell depth.
    for (k, p, depth0) in [(isometry, Y / 2000.0, 4e-3), (linear, P, 2e-6)] {
        let depth: Vec<f64> = (1..=12).map(|i| depth0 * i as f64).collect();
        let force: Vec<f64> = depth.iter().map(|d| k * p * R * d).collect();
        // With uncertainties too: 1 % scatter about the line, σ given.
        let sigma: Vec<f64> = force.iter().map(|f| 0.01 * f).collect();
        let noisy: Vec<f64> = force
            .iter()
            .enumerate()
            .map(|(i, f)| f * (1.0 + 0.01 * [0.3, -0.8, 0.5, 1.1, -0.2, -0.6][i % 6]))
            .collect();
        for c in [
            Curve {
                depth: depth.clone(),
                force,
                sigma: None,
            },
            Curve {
                depth,
                force: noisy,
                sigma: Some(sigma),
            },
        ] {
            match fit(&c, &setup(Some(T), false), m) {
                Err(FitError::NotIdentifiable(msg)) => {
                    assert!(msg.contains("straight line"), "{msg}");
                    let kk: f64 = msg
                        .split("K = ")
                        .nth(1)
                        .and_then(|r| r.split(' ').next())
                        .and_then(|v| v.parse().ok())
                        .expect("K in the message");
                    assert!((kk / (k * p * R) - 1.0).abs() < 1e-2, "{msg}");
                }
                other => panic!("expected a refusal, got {other:?}"),
            }
        }
    }
}
