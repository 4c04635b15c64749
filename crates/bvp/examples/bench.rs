//! Times the reference problems (scipy's test problems and Bratu's) at tol = 1e-6.
//!
//! `cargo run --release -p shellindent-bvp --example bench -- [--repeat N] [--tol T]`
//! prints one JSON line per problem:
//! `{"problem", "median_s", "repeats", "nodes", "max_error", "status"}`,
//! the same shape as `bench/scipy_bvp.py`, so that `bench/bvp.sh` can print the ratios.

use shellindent_bvp::reference_problems as refp;
use shellindent_bvp::{solve, Method, Options};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut repeat = 20usize;
    let mut tol = 1e-6;
    let mut only: Option<String> = None;
    let mut method = Method::Lobatto4;
    let mut i = 1;
    while i < args.len() {
        match args[i].as_str() {
            "--repeat" => {
                repeat = args
                    .get(i + 1)
                    .and_then(|v| v.parse().ok())
                    .unwrap_or(repeat);
                i += 1;
            }
            "--tol" => {
                tol = args.get(i + 1).and_then(|v| v.parse().ok()).unwrap_or(tol);
                i += 1;
            }
            "--method" => {
                method = match args.get(i + 1).map(String::as_str) {
                    Some("lobatto4") => Method::Lobatto4,
                    Some("mirk6") => Method::Mirk6,
                    other => {
                        eprintln!("bench: --method {other:?}: expected lobatto4 or mirk6");
                        std::process::exit(2);
                    }
                };
                i += 1;
            }
            "--only" => {
                only = args.get(i + 1).cloned();
                i += 1;
            }
            other => {
                eprintln!("bench: unknown argument {other:?} (accepted: --repeat N, --tol T, --method lobatto4|mirk6, --only NAME)");
                std::process::exit(2);
            }
        }
        i += 1;
    }
    let opt = Options {
        tol,
        method,
        ..Default::default()
    };
    for p in refp::all() {
        if only.as_deref().is_some_and(|o| o != p.name()) {
            continue;
        }
        let mut times = Vec::with_capacity(repeat);
        let mut last = None;
        for _ in 0..repeat.max(1) {
            let g = p.guess();
            let t0 = Instant::now();
            let sol = solve(p.as_ref(), g, &opt);
            times.push(t0.elapsed().as_secs_f64());
            last = Some(sol);
        }
        times.sort_by(f64::total_cmp);
        let median = times[times.len() / 2];
        let min = times[0];
        match last {
            Some(Ok(sol)) => {
                let (a, b) = sol.interpolant.domain();
                let err = (0..=1000)
                    .map(|k| a + (b - a) * k as f64 / 1000.0)
                    .map(|x| (sol.eval(x)[0] - p.exact(x)).abs())
                    .fold(0.0, f64::max);
                println!(
                    "{{\"problem\": \"{}\", \"median_s\": {:e}, \"min_s\": {:e}, \"repeats\": {}, \"nodes\": {}, \"max_error\": {:e}, \"status\": \"{:?}\"}}",
                    p.name(), median, min, times.len(), sol.stats.nodes, err, sol.status
                );
            }
            Some(Err(e)) => eprintln!("{}: {e}", p.name()),
            None => {}
        }
    }
}
