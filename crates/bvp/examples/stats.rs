//! Solver statistics of the reference problems at tol = 1e-6 (rounds, Newton iterations,
//! evaluations, nodes): `cargo run --release -p shellindent-bvp --example stats`.
use shellindent_bvp::reference_problems as refp;
use shellindent_bvp::{solve, Options};

fn main() {
    for p in refp::all() {
        match solve(p.as_ref(), p.guess(), &Options::with_tol(1e-6)) {
            Ok(s) => println!("{:16} {:?}", p.name(), s.stats),
            Err(e) => println!("{:16} {e}", p.name()),
        }
    }
}
