use shellindent_theory::stability::{self, banded, base, chebyshev};
use std::time::Instant;
fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let (tau, m, d0) = (a[0], a[1], a[2]);
    let step = a.get(3).copied().unwrap_or(banded::STEP);
    let t = Instant::now();
    let b = stability::base_state(tau, d0).unwrap();
    let btol = a.get(5).copied().unwrap_or(1e-9);
    let b = if btol != 1e-9 {
        base::solve_from(&b, tau, d0, btol).unwrap()
    } else {
        b
    };
    println!(
        "base adaptive {:.3} s, {} nodes",
        t.elapsed().as_secs_f64(),
        b.sol_nodes()
    );
    let t = Instant::now();
    let b2 = base::solve_fixed(&b, d0 * 1.001).unwrap();
    println!("base fixed {:.4} s", t.elapsed().as_secs_f64());
    let t = Instant::now();
    let b3 = base::solve_from(&b, tau, d0 * 1.001, 1e-9).unwrap();
    println!(
        "base solve_from {:.4} s, F fixed {} from {}",
        t.elapsed().as_secs_f64(),
        b2.force,
        b3.force
    );
    let mut g = banded::ModeGrid::new(&b);
    g.step = step;
    let t = Instant::now();
    let e = banded::eigen(&g, &b, m, None).unwrap();
    println!(
        "eigen {:.4} s: lambda {} ({} nodes, {} its)",
        t.elapsed().as_secs_f64(),
        e.lambda,
        e.s.len(),
        e.iterations
    );
    // secant in delta
    let (mut da, mut la) = (d0, e.lambda);
    let mut db = d0 * 1.002;
    let mut bb = base::solve_fixed(&b, db).unwrap();
    let mut lb = banded::eigen(&g, &bb, m, None).unwrap().lambda;
    let t = Instant::now();
    for _ in 0..30 {
        let dn = db - lb * (db - da) / (lb - la);
        if (dn - db).abs() < 1e-12 * db {
            break;
        }
        da = db;
        la = lb;
        db = dn;
        bb = base::solve_fixed(&bb, db).unwrap();
        lb = banded::eigen(&g, &bb, m, None).unwrap().lambda;
    }
    println!(
        "banded Delta_n {db:.10} ({:.3} s)",
        t.elapsed().as_secs_f64()
    );
    if a.len() > 4 {
        let t = Instant::now();
        let (dd, _, k) = chebyshev::dense_neutral(&b, m, a[4] as usize, 1.01).unwrap();
        println!(
            "dense Delta_n {dd:.10} ({k} solves, {:.2} s)",
            t.elapsed().as_secs_f64()
        );
    }
}
