//! Times the reference problems (scipy's test problems and Bratu's) at tol = 1e-6.
//!
//! `cargo run --release -p shellindent-bvp --example bench -- [--repeat N] [--tol T]
//! [--method lobatto4|mirk6] [--differences | --jacobians-as-scipy] [--only NAME]`
//! prints one JSON line per problem:
//! `{"problem", "median_s", "repeats", "nodes", "max_error", "status"}`,
//! the same shape as `bench/scipy_bvp.py`, so that `bench/bvp.sh` can print the ratios.

use clap::Parser;
use shellindent_bvp::reference_problems as refp;
use shellindent_bvp::{solve, BvpProblem, Method, Options};
use std::time::Instant;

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

/// The problems that bench/scipy_bvp.py solves without `fun_jac` (scipy differences them).
const WITHOUT_FUN_JAC_IN_SCIPY: &[&str] =
    &["shock", "big", "nonlinear_bc", "bratu_lower", "bratu_upper"];

/// Times the reference problems of shellindent-bvp.
#[derive(Parser)]
struct Args {
    /// Solves per problem (the median time is printed).
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    repeat: u32,
    /// Tolerance of the solver.
    #[arg(long, default_value_t = 1e-6, value_parser = positive)]
    tol: f64,
    /// The collocation method.
    #[arg(long, default_value = "lobatto4", value_parser = ["lobatto4", "mirk6"])]
    method: String,
    /// Only the problem of this name.
    #[arg(long, value_name = "NAME")]
    only: Option<String>,
    /// Hide every analytic Jacobian: the solver differences f and g.
    #[arg(long, conflicts_with = "jacobians_as_scipy")]
    differences: bool,
    /// Hide the analytic Jacobians only where the scipy peer has none (shock, big,
    /// nonlinear_bc, bratu_*), so that both sides difference the same functions.
    #[arg(long)]
    jacobians_as_scipy: bool,
}

/// A finite number > 0.
fn positive(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(format!(
            "{v} is out of range: it must be a finite number > 0"
        )),
        Err(_) => Err(format!("{s:?} is not a number")),
    }
}

fn main() {
    let args = Args::parse();
    let (repeat, tol, only) = (args.repeat as usize, args.tol, args.only.clone());
    let method = match args.method.as_str() {
        "mirk6" => Method::Mirk6,
        _ => Method::Lobatto4,
    };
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
            let differenced = args.differences
                || (args.jacobians_as_scipy && WITHOUT_FUN_JAC_IN_SCIPY.contains(&p.name()));
            let sol = if differenced {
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
