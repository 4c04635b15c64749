//! Observed convergence under mesh refinement (ignored by default; prints tables).
//!
//! `cargo test -p shellindent-sim --release --test convergence -- --ignored --nocapture --test-threads 1`

mod common;
use common::*;

#[test]
#[ignore]
fn convergence_reissner() {
    println!("Reissner k_num/k_R (clamped cap radius L, h_min = l_b/fine, h_max = l_b/2)");
    println!("{:>6} {:>6} {:>8} {:>10}", "L/l_b", "fine", "nodes", "k/k_R");
    for &(cap, fine) in &[(20.0, 6.0), (20.0, 12.0), (20.0, 18.0), (10.0, 12.0), (30.0, 12.0)] {
        let (k, n) = reissner_k(cap, fine, 0.5);
        println!("{cap:>6} {fine:>6} {n:>8} {k:>10.5}");
    }
}

#[test]
#[ignore]
fn convergence_pressurized() {
    println!("pressurized k_num/k_th (cap 6 l_slow, h_min = l_fast/fine, h_max = l_slow/4)");
    println!("{:>6} {:>6} {:>8} {:>10} {:>12}", "tau", "fine", "nodes", "k/k_th", "infl err");
    for &tau in &[10.0, 52.5] {
        for &fine in &[2.0, 4.0, 8.0] {
            let (k, n, e) = pressurized_k(tau, fine, 6.0, 0.25);
            println!("{tau:>6} {fine:>6} {n:>8} {k:>10.5} {e:>12.2e}");
        }
        let (k, n, e) = pressurized_k(tau, 4.0, 9.0, 0.25);
        println!("{tau:>6} {:>6} {n:>8} {k:>10.5} {e:>12.2e}  (cap 9 l_slow)", 4.0);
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
