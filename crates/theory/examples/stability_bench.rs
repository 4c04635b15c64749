//! Benchmark: `stability::onset` over `COUNT` values of τ spaced geometrically in
//! [`LO`, `HI`] (defaults 50 values in [26.2, 378]), each continued from the previous one,
//! as `shellindent stability --tau 26.2:378:50 --log` does. Prints the total wall time, the
//! dense solves and the load average (the machine is shared).
//!
//! `cargo run --release -p shellindent-theory --example stability_bench [COUNT LO HI]`

use shellindent_theory::stability;
use std::time::Instant;

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let count: usize = a.first().and_then(|s| s.parse().ok()).unwrap_or(50);
    let lo: f64 = a.get(1).and_then(|s| s.parse().ok()).unwrap_or(26.2);
    let hi: f64 = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(378.0);
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let t = Instant::now();
    let mut prev = None;
    let mut solves = 0;
    for i in 0..count {
        let tau = lo * (hi / lo).powf(i as f64 / (count.max(2) - 1) as f64);
        match stability::onset_from(tau, prev.as_ref()) {
            Ok(o) => {
                solves += o.eigen_solves;
                println!(
                    "tau {tau:.4} delta_c {:.8} m_c {} m_cont {:.4} delta_cont {:.8} hoop {:.8} [{} eig, {} base] ({:.2} s)",
                    o.delta_c,
                    o.m_c,
                    o.m_c_continuous,
                    o.delta_c_continuous,
                    o.hoop_onset,
                    o.eigen_solves,
                    o.base_solves,
                    t.elapsed().as_secs_f64()
                );
                prev = Some(o);
            }
            Err(e) => {
                println!("tau {tau:.4}: {e}");
                prev = None;
            }
        }
    }
    println!(
        "{count} values of tau in [{lo}, {hi}]: {:.2} s, {solves} eigenvalue solves; load average before: {}",
        t.elapsed().as_secs_f64(),
        load.trim()
    );
}
