//! Benchmark: `stability::onset` over `COUNT` values of τ spaced geometrically in
//! [`LO`, `HI`] (defaults 50 values in [26.2, 378]), each continued from the previous one,
//! as `shellindent stability --tau 26.2:378:50 --log` does. Prints the total wall time, its
//! ratio to the 5 s target of issue 12 (50 values), the eigenvalue solves and the load
//! average (the machine is shared). No peer program computes this onset, so there is no
//! side-by-side run; the dense Chebyshev method of the tests is ~100× slower per τ.
//!
//! `cargo run --release -p shellindent-theory --example stability_bench [COUNT LO HI]`

use shellindent_theory::stability;
use std::time::Instant;

/// CPU seconds of this process so far (user + system, from /proc/self/stat; 0 elsewhere).
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the command name (which is in parentheses): utime and stime are the
    // 12th and 13th, in clock ticks of 1/100 s.
    let rest = stat.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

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
    let wall = t.elapsed().as_secs_f64();
    let cpu = cpu_seconds();
    println!(
        "{count} values of tau in [{lo}, {hi}]: wall {wall:.2} s ({:.2} x the target of 0.1 s per tau), \
         CPU {cpu:.2} s ({:.3} s per tau, {:.2} x the target); {solves} eigenvalue solves; \
         load average before: {}, after: {}",
        wall / (0.1 * count as f64),
        cpu / count as f64,
        cpu / (0.1 * count as f64),
        load.trim(),
        std::fs::read_to_string("/proc/loadavg").unwrap_or_default().trim()
    );
}
