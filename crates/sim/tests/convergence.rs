//! Observed convergence under mesh refinement (ignored by default; prints tables).
//!
//! `cargo test -p shellindent-sim --release --test convergence -- --ignored --nocapture --test-threads 1`

#![allow(clippy::field_reassign_with_default, clippy::needless_range_loop)]

mod common;
use common::*;

#[test]
#[ignore]
fn convergence_reissner() {
    println!("Reissner k_num/k_R (clamped cap radius L, h_min = l_b/fine, h_max = l_b/2)");
    println!(
        "{:>6} {:>6} {:>8} {:>10}",
        "L/l_b", "fine", "nodes", "k/k_R"
    );
    for &(cap, fine) in &[
        (20.0, 6.0),
        (20.0, 12.0),
        (20.0, 18.0),
        (10.0, 12.0),
        (30.0, 12.0),
    ] {
        let (k, n) = reissner_k(cap, fine, 0.5);
        println!("{cap:>6} {fine:>6} {n:>8} {k:>10.5}");
    }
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
        }
    }
}

#[test]
#[ignore]
fn convergence_pinched_hemisphere() {
    println!("pinched hemisphere u (reference 0.094 / 0.0924)");
    println!("{:>6} {:>8} {:>10}", "h", "nodes", "u");
    for &h in &[0.5, 0.35, 0.25, 0.18] {
        let (u, n) = pinched_hemisphere(h);
        println!("{h:>6} {n:>8} {u:>10.5}");
    }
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
