//! Benchmark: the onsets at `COUNT` values of τ spaced geometrically in [`LO`, `HI`]
//! (defaults 50 values in [26.2, 378]) on `THREADS` threads (default: the available cores) by
//! [`stability::onset_sweep`], the function `shellindent stability --tau LO:HI:COUNT --log
//! [--threads N]` runs. Prints the wall and CPU times, their ratios to the 5 s target of
//! issue 12 (50 values), CPU/threads (the wall time an idle machine would give), the
//! eigenvalue solves and the load average (the machine is shared). No peer program computes
//! this onset, so there is no side-by-side run; the dense Chebyshev method of the tests is
//! ~100× slower per τ.
//!
//! `cargo run --release -p shellindent-theory --example stability_bench [COUNT LO HI THREADS]`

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
    let threads: usize = a
        .get(3)
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let taus: Vec<f64> = (0..count)
        .map(|i| lo * (hi / lo).powf(i as f64 / (count.max(2) - 1) as f64))
        .collect();
    let t = Instant::now();
    let onsets = match stability::onset_sweep(&taus, threads, |_| {}) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    let wall = t.elapsed().as_secs_f64();
    let cpu = cpu_seconds();
    let mut solves = 0;
    for o in &onsets {
        solves += o.eigen_solves;
        println!(
            "tau {} delta_c {} m_c {} m_cont {} delta_cont {} hoop {} [{} eig, {} base]",
            o.tau,
            o.delta_c,
            o.m_c,
            o.m_c_continuous,
            o.delta_c_continuous,
            o.hoop_onset,
            o.eigen_solves,
            o.base_solves,
        );
    }
    println!(
        "{count} values of tau in [{lo}, {hi}] on {threads} threads: wall {wall:.2} s ({:.2} x the \
         target of 0.1 s per tau), CPU {cpu:.2} s ({:.3} s per tau, {:.2} x the target), \
         CPU/threads {:.2} s (the wall time of an idle machine, {:.2} x the target); \
         {solves} eigenvalue solves; load average before: {}, after: {}",
        wall / (0.1 * count as f64),
        cpu / count as f64,
        cpu / (0.1 * count as f64),
        cpu / threads as f64,
        cpu / threads as f64 / (0.1 * count as f64),
        load.trim(),
        std::fs::read_to_string("/proc/loadavg")
            .unwrap_or_default()
            .trim()
    );
}
