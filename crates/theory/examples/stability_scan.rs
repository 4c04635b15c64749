use shellindent_theory::stability::{self, banded, base};
use std::time::Instant;
fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let (tau, d0, m0, m1, dm) = (a[0], a[1], a[2], a[3], a[4]);
    let t = Instant::now();
    let b = stability::base_state(tau, d0).unwrap();
    let b = base::solve_from(&b, tau, d0, 1e-8).unwrap();
    println!(
        "base {:.3} s, {} nodes",
        t.elapsed().as_secs_f64(),
        b.sol_nodes()
    );
    let g = banded::ModeGrid::new(&b);
    let mut m = m0;
    while m <= m1 + 1e-9 {
        let t = Instant::now();
        let sh = a.get(5).copied().unwrap_or(0.0);
        let dummy_s = [0.0, 1.0];
        let dummy_y = [0.0; 16];
        let e = banded::eigen(
            &g,
            &b,
            m,
            Some(banded::Start {
                s: &dummy_s,
                y: &dummy_y,
                shift: sh,
            }),
        );
        match e {
            Some(e) => println!(
                "m {m:.3} lambda {:.10} nodes {} its {} ({:.4} s)",
                e.lambda,
                e.s.len(),
                e.iterations,
                t.elapsed().as_secs_f64()
            ),
            None => println!("m {m:.3} none"),
        }
        m += dm;
    }
}
