//! Observed convergence under mesh refinement (ignored by default: minutes; prints tables
//! and asserts the observed order of the mesh error, second order for this discretization).
//!
//! `cargo test -p shellindent-sim --release --test convergence -- --ignored --nocapture --test-threads 1`

#![allow(clippy::field_reassign_with_default, clippy::needless_range_loop)]

mod common;
use common::*;

/// Observed order p of `v(h) = v* + a h^p` from three refinements (h1 > h2 > h3): the root
/// of `(h1^p − h2^p)/(h2^p − h3^p) = (v1 − v2)/(v2 − v3)` by bisection on [0.25, 6].
fn observed_order(h: [f64; 3], v: [f64; 3]) -> f64 {
    let target = (v[0] - v[1]) / (v[1] - v[2]);
    let g = |p: f64| (h[0].powf(p) - h[1].powf(p)) / (h[1].powf(p) - h[2].powf(p)) - target;
    let (mut a, mut b) = (0.25, 6.0);
    if g(a) * g(b) > 0.0 {
        return f64::NAN;
    }
    for _ in 0..100 {
        let m = 0.5 * (a + b);
        if g(a) * g(m) <= 0.0 {
            b = m;
        } else {
            a = m;
        }
    }
    0.5 * (a + b)
}

#[test]
#[ignore]
fn convergence_reissner() {
    println!("Reissner k_num/k_R (clamped cap radius L, h_min = l_b/fine, h_max = l_b/2)");
    println!(
        "{:>6} {:>6} {:>8} {:>10}",
        "L/l_b", "fine", "nodes", "k/k_R"
    );
    let mut refined = vec![];
    for &(cap, fine) in &[
        (20.0, 6.0),
        (20.0, 12.0),
        (20.0, 18.0),
        (10.0, 12.0),
        (30.0, 12.0),
    ] {
        let (k, n) = reissner_k(cap, fine, 0.5);
        println!("{cap:>6} {fine:>6} {n:>8} {k:>10.5}");
        if cap == 20.0 {
            refined.push(k);
        }
    }
    // measured (issue 6): 0.98008, 0.99665, 1.00022 → order 1.75 (the coarse h_max = ℓ_b/2
    // far field and the pole fan pull it below 2)
    let p = observed_order(
        [1.0 / 6.0, 1.0 / 12.0, 1.0 / 18.0],
        [refined[0], refined[1], refined[2]],
    );
    println!("observed order {p:.2}");
    assert!(p > 1.4 && p < 2.6, "observed order {p}");
}

#[test]
#[ignore]
fn convergence_pressurized() {
    println!("pressurized k_num/k_th (cap L in l_slow, h_min = l_fast/fine, h_max = l_slow/2)");
    println!(
        "{:>6} {:>6} {:>6} {:>8} {:>10} {:>12}",
        "tau", "L", "fine", "nodes", "k/k_th", "pole infl"
    );
    for &tau in &[10.0, 52.5] {
        let mut refined = vec![];
        for &(cap, fine) in &[
            (12.0, 4.0),
            (12.0, 8.0),
            (12.0, 12.0),
            (12.0, 16.0),
            (6.0, 8.0),
            (18.0, 8.0),
        ] {
            let (k, n, e) = pressurized_k(tau, fine, cap, 0.5);
            println!("{tau:>6} {cap:>6} {fine:>6} {n:>8} {k:>10.5} {e:>12.2e}");
            if cap == 12.0 && fine <= 12.0 {
                refined.push(k);
            }
        }
        // measured (issue 6): τ = 10: 0.98662, 1.00101, 1.00436 (order 1.6); τ = 52.5:
        // 0.99492, 1.00214, 1.00379 (order 1.6)
        let p = observed_order(
            [0.25, 0.125, 1.0 / 12.0],
            [refined[0], refined[1], refined[2]],
        );
        println!("τ = {tau}: observed order {p:.2}");
        assert!(p > 1.3 && p < 2.7, "τ = {tau}: observed order {p}");
    }
}

#[test]
#[ignore]
fn convergence_pinched_hemisphere() {
    println!("pinched hemisphere u (reference 0.094 / 0.0924)");
    println!("{:>6} {:>8} {:>10}", "h", "nodes", "u");
    let mut us = vec![];
    for &h in &[0.5, 0.35, 0.25, 0.18] {
        let (u, n) = pinched_hemisphere(h);
        println!("{h:>6} {n:>8} {u:>10.5}");
        us.push(u);
    }
    // measured (issue 6): 0.09358, 0.09346, 0.09347, 0.09349: converged to 1e-4 already on
    // the coarsest mesh (no order to observe); the finer meshes agree to 3× that spread
    let spread = us
        .iter()
        .skip(1)
        .fold(0.0f64, |a, u| a.max((u - us[3]).abs()));
    assert!(spread < 3e-5 * 3.0, "spread {spread}");
}

#[test]
#[ignore]
fn study_pressurized() {
    let cfgs: Vec<Vec<f64>> = std::env::var("CFGS")
        .unwrap_or_default()
        .split(';')
        .filter(|c| !c.is_empty())
        .map(|c| c.split(',').map(|x| x.parse().unwrap_or(0.0)).collect())
        .collect();
    for c in cfgs {
        let (k, n, e) = pressurized_k_at(c[0], c[1], c[2], c[3], c.get(4).copied().unwrap_or(1e-3));
        println!(
            "tau {} fine {} cap {} hmax {} depth/t {:?}: nodes {n} k/k_th {k:.5} infl {e:.2e}",
            c[0],
            c[1],
            c[2],
            c[3],
            c.get(4)
        );
    }
}
