//! Benchmark: the fit of a 200-point curve (the paper's shell, τ = 52.5, δ = 0.25–50 mm,
//! 1 % noise), tabulation cached, with both kinds of 95 % intervals. The first (cold) fit
//! includes reading the tables from the cache (or building them); then the median of 20 fits.
//!
//! `cargo run --release -p shellindent-fit --example fit_benchmark [-- CACHE_DIR]`
//! (default cache: target/tmp/fit-cache).

use shellindent_fit::estimator::{fit, Setup};
use shellindent_fit::force_model::{ForceModel, Join};
use shellindent_fit::measured_curve::Curve;
use std::time::Instant;

fn main() {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "target/tmp/fit-cache".into());
    let t0 = Instant::now();
    let model = ForceModel::new(Join::Continuous, Some(dir.into())).expect("tables");
    let (p, y, r, t, nu) = (1e5, 2.1e7, 1.0, 3e-4, 0.3);
    let c_tau = r * r * (12.0f64 * (1.0 - nu * nu)).sqrt() / t;
    model
        .prepare(c_tau * p / y / 1.5, c_tau * p / y * 1.5)
        .expect("tables");
    let t_tables = t0.elapsed().as_secs_f64();
    let depth: Vec<f64> = (1..=200).map(|i| 2.5e-4 * i as f64).collect();
    let mut state = 0x2545F4914F6CDD1Du64;
    let mut normal = || {
        let mut u = || {
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            ((state.wrapping_mul(0x2545F4914F6CDD1D) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let (a, b) = (u(), u());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    };
    let force: Vec<f64> = depth
        .iter()
        .map(|&d| {
            let u = (d * y / (p * r * r)).ln();
            let k = model.stiffness(u, Some((c_tau * p / y).ln())).expect("k");
            p * r * d * k.y.exp() * (1.0 + 0.01 * normal())
        })
        .collect();
    let curve = Curve {
        depth,
        force,
        sigma: None,
    };
    let setup = Setup {
        radius: r,
        poisson: nu,
        thickness: Some(t),
        fit_pressure: true,
        fit_stretching: true,
        fit_offset: false,
        pressure: None,
        stretching: None,
        offset: 0.0,
    };
    let mut times = vec![];
    let mut last = None;
    for _ in 0..20 {
        let t1 = Instant::now();
        last = Some(fit(&curve, &setup, &model).expect("fits"));
        times.push(t1.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    let f = last.expect("one fit");
    println!(
        "tables (cache read or build) {t_tables:.3} s; fit of 200 points with profile and covariance intervals: median {:.4} s, min {:.4} s, max {:.4} s ({} iterations, {} evaluations); p = {:.6e} Pa, Et = {:.6e} N/m",
        times[10], times[0], times[19], f.iterations, f.evaluations, f.pressure, f.stretching
    );
}
