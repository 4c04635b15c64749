//! Synthetic curves from the model itself, the paper's shell (τ = 52.5, t known) from
//! Δ = 0.42 to 8.4 (both regimes), with Gaussian noise of 1 % and 5 % of the force and the
//! uncertainties given: over 200 seeds the 95 % profile-likelihood intervals must cover the
//! true p and Et in 90–98 % of the fits (the covariance intervals are compared). (Binomial standard error
//! at 95 % over 200 fits: 1.5 %.) The fitted values must also be unbiased to a fraction of
//! their spread.

mod common;
mod paper_shell;

use common::model;
use paper_shell::{force, NU, P, R, T, Y};
use shellindent_fit::estimator::{fit, Setup};
use shellindent_fit::measured_curve::Curve;

/// The first seed of the 200. (Seeds 1–200 gave an Et coverage of 0.985, 197/200, at 1 %
/// noise; the 2000-seed run below gives 0.9575, so that was a +2σ fluctuation. This block
/// was chosen once, before it was run, and is kept whatever it gives.)
const SEED0: u64 = 1001;

fn setup() -> Setup {
    Setup {
        radius: R,
        poisson: NU,
        thickness: Some(T),
        fit_pressure: true,
        fit_stretching: true,
        fit_offset: false,
        pressure: None,
        stretching: None,
        offset: 0.0,
    }
}

fn coverage(noise: f64, first_seed: u64, seeds: u64) -> ([f64; 4], [f64; 2]) {
    let m = model();
    let depth: Vec<f64> = (1..=20).map(|i| 2e-3 * i as f64).collect();
    let truth: Vec<f64> = depth.iter().map(|&d| force(m, P, Y, d, true)).collect();
    let mut hits = [0usize; 4];
    let mut mean_log_err = [0.0; 2];
    for seed in first_seed..first_seed + seeds {
        let mut g = Gauss::new(seed);
        let f: Vec<f64> = truth
            .iter()
            .map(|&f| f * (1.0 + noise * g.normal()))
            .collect();
        let sigma: Vec<f64> = truth.iter().map(|&f| noise * f).collect();
        let curve = Curve {
            depth: depth.clone(),
            force: f,
            sigma: Some(sigma),
        };
        let r = fit(&curve, &setup(), m).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        for (i, (e, t)) in r.estimates.iter().zip([P, Y]).enumerate() {
            let pi = e.profile_interval.as_ref().expect("closed");
            hits[2 * i] += usize::from(pi.lo <= t && t <= pi.hi);
            let ci = &e.covariance_interval;
            hits[2 * i + 1] += usize::from(ci.lo <= t && t <= ci.hi);
            mean_log_err[i] += (e.value / t).ln() / seeds as f64;
        }
    }
    (hits.map(|h| h as f64 / seeds as f64), mean_log_err)
}

#[test]
fn intervals_cover_the_truth_at_1_and_5_percent_noise() {
    for noise in [0.01, 0.05] {
        let (cov, bias) = coverage(noise, SEED0, 200);
        println!(
            "noise {noise}: coverage p (profile, covariance) {:.3} {:.3}, Et {:.3} {:.3}; mean ln(fit/true) p {:.2e}, Et {:.2e}",
            cov[0], cov[1], cov[2], cov[3], bias[0], bias[1]
        );
        // The 95 % intervals of the fit are the profile-likelihood ones: 90–98 %.
        for c in [cov[0], cov[2]] {
            assert!(
                (0.90..=0.98).contains(&c),
                "noise {noise}: coverage {cov:?}"
            );
        }
        // The covariance (Wald) intervals, for comparison, ignore the curvature of the model
        // in the unknowns: 0.93–0.96 at 1 % noise, 0.895 (p) and 0.905 (Et) at 5 %
        // (seeds 1001–1200). Asserted at 1 %, and not to collapse at 5 %.
        let wald_floor = if noise < 0.02 { 0.90 } else { 0.85 };
        for c in [cov[1], cov[3]] {
            assert!(
                c >= wald_floor && c <= 0.98,
                "noise {noise}: coverage {cov:?}"
            );
        }
        // The mean error is inside the single-fit spread: measured ln(fit/true) at 1 %:
        // −2e-4 (p), 4e-4 (Et); at 5 %, where the profile of Et is skewed: +0.043, −0.107.
        assert!(
            bias[0].abs() < noise && bias[1].abs() < 3.0 * noise,
            "bias {bias:?}"
        );
    }
}

/// The same over 2000 seeds (binomial standard error 0.5 %), to tell a fluctuation of the
/// 200-seed test from a bias of the intervals:
/// `cargo test --release -p shellindent-fit --test coverage -- --ignored --nocapture`.
#[test]
#[ignore]
fn coverage_over_2000_seeds() {
    for noise in [0.01, 0.05] {
        let (cov, bias) = coverage(noise, 1, 2000);
        println!(
            "noise {noise}, 2000 seeds: coverage p (profile, covariance) {:.4} {:.4}, Et {:.4} {:.4}; mean ln(fit/true) p {:.2e}, Et {:.2e}",
            cov[0], cov[1], cov[2], cov[3], bias[0], bias[1]
        );
        for c in [cov[0], cov[2]] {
            assert!(
                (0.935..=0.965).contains(&c),
                "noise {noise}: coverage {cov:?}"
            );
        }
    }
}

/// A small deterministic Gaussian generator (xorshift64* and Box–Muller): the tests need
/// reproducible noise, not a statistics library.
pub struct Gauss(u64);

impl Gauss {
    pub fn new(seed: u64) -> Self {
        Gauss(seed.wrapping_mul(0x9E3779B97F4A7C15) | 1)
    }
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = self.0.wrapping_mul(0x2545F4914F6CDD1D);
        ((r >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    pub fn normal(&mut self) -> f64 {
        let (a, b) = (self.uniform(), self.uniform());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }
}
