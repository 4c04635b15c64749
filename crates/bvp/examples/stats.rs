//! Solver statistics of the reference problems (default tol = 1e-6, the fourth-order method) (rounds, Newton iterations,
//! evaluations, nodes): `cargo run --release -p shellindent-bvp --example stats`.
use shellindent_bvp::reference_problems as refp;
use shellindent_bvp::{solve, Method, Options};

/// `--method mirk6` and `--tol T` select the discretization and the tolerance.
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1).cloned())
    };
    let method = match arg("--method").as_deref() {
        Some("mirk6") => Method::Mirk6,
        _ => Method::Lobatto4,
    };
    let tol = arg("--tol").and_then(|t| t.parse().ok()).unwrap_or(1e-6);
    let opt = Options {
        tol,
        method,
        ..Default::default()
    };
    for p in refp::all() {
        match solve(p.as_ref(), p.guess(), &opt) {
            Ok(s) => println!("{:16} {:?}", p.name(), s.stats),
            Err(e) => println!("{:16} {e}", p.name()),
        }
    }
}
