//! Times the reference problems (scipy's test problems and Bratu's) at tol = 1e-6.
//!
//! `cargo run --release -p shellindent-bvp --example bench -- [--repeat N] [--tol T]
//! [--method lobatto4|mirk6] [--differences | --jacobians-as-scipy] [--only NAME]`
//! (`--differences`: analytic Jacobians hidden, the solver differences f and g;
//! `--jacobians-as-scipy`: hidden only where the scipy peer has none)
//! prints one JSON line per problem:
//! `{"problem", "median_s", "repeats", "nodes", "max_error", "status"}`,
//! the same shape as `bench/scipy_bvp.py`, so that `bench/bvp.sh` can print the ratios.

use shellindent_bvp::reference_problems as refp;
use shellindent_bvp::{solve, BvpProblem, Method, Options};

/// A reference problem with its analytic Jacobians hidden, so that the solver differences
/// `f` and `g` (as scipy does when `fun_jac`/`bc_jac` are not given).
struct Differences<'a>(&'a dyn refp::Reference);

impl BvpProblem for Differences<'_> {
    fn dimension(&self) -> usize {
        self.0.dimension()
    }
    fn parameters(&self) -> usize {
        self.0.parameters()
    }
    fn rhs(&self, x: f64, y: &[f64], p: &[f64], f: &mut [f64]) {
        self.0.rhs(x, y, p, f)
    }
    fn bc(&self, ya: &[f64], yb: &[f64], p: &[f64], g: &mut [f64]) {
        self.0.bc(ya, yb, p, g)
    }
    fn singular_term(&self) -> Option<Vec<f64>> {
        self.0.singular_term()
    }
}
use std::time::Instant;

const ALL: &[&str] = &[
    "exp",
    "sturm_liouville",
    "emden",
    "shock",
    "big",
    "nonlinear_bc",
    "bratu_lower",
    "bratu_upper",
];
const WITHOUT_FUN_JAC_IN_SCIPY: &[&str] =
    &["shock", "big", "nonlinear_bc", "bratu_lower", "bratu_upper"];

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut repeat = 20usize;
    let mut tol = 1e-6;
    let mut only: Option<String> = None;
    let mut method = Method::Lobatto4;
    // Problems whose analytic Jacobians are hidden: none, all (`--differences`), or those
    // that scipy's peer solves with differences (`--jacobians-as-scipy`: no `fun_jac` in
    // bench/scipy_bvp.py).
    let mut differences: &[&str] = &[];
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
            "--differences" => differences = ALL,
            "--jacobians-as-scipy" => differences = WITHOUT_FUN_JAC_IN_SCIPY,
            "--only" => {
                only = args.get(i + 1).cloned();
                i += 1;
            }
            other => {
                eprintln!("bench: unknown argument {other:?} (accepted: --repeat N, --tol T, --method lobatto4|mirk6, --differences, --jacobians-as-scipy, --only NAME)");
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
            let sol = if differences.contains(&p.name()) {
                solve(&Differences(p.as_ref()), g, &opt)
            } else {
                solve(p.as_ref(), g, &opt)
            };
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
