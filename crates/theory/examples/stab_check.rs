use shellindent_theory::stability::{self, base, chebyshev};
use std::time::Instant;
fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let (tau, m, d0) = (args[0], args[1], args[2]);
    let t = Instant::now();
    let b = stability::base_state(tau, 2.45).unwrap();
    let b = base::solve_from(&b, tau, d0 * 0.98, 1e-9).unwrap();
    let (dd, _, k) = chebyshev::dense_neutral(&b, m, 120, 1.01).unwrap();
    let (dd2, _, _) = chebyshev::dense_neutral(&b, m, 160, 1.01).unwrap();
    println!(
        "dense N=120 {dd:.10} N=160 {dd2:.10} ({k} solves, {:.2}s)",
        t.elapsed().as_secs_f64()
    );
    let t = Instant::now();
    match stability::neutral_bvp(&b, m, 1.02) {
        Ok(s) => println!(
            "bvp {:.10} rel diff {:.2e} residual {:.2e} nodes {} ({:.2}s)",
            s.delta,
            (s.delta / dd - 1.0).abs(),
            s.linear_residual(),
            s.stats().nodes,
            t.elapsed().as_secs_f64()
        ),
        Err(e) => println!("bvp failed: {e} ({:.2}s)", t.elapsed().as_secs_f64()),
    }
}
