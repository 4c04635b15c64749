use shellindent_theory::bending::{linear_stiffness, BendingShell};
fn main() {
    for tau in [5.0, 52.5, 378.0] {
        let b = BendingShell::new(tau, 0.3).unwrap();
        let t0 = std::time::Instant::now();
        let (sols, err) = b.sweep_depth(&[0.001, 0.01, 0.1, 0.5, 1.0, 2.0, 2.4], 1e-6);
        println!(
            "τ={tau}: {:?} err={:?}",
            t0.elapsed(),
            err.map(|e| e.to_string())
        );
        for s in &sols {
            println!(
                "  Δ={} F/Δ={:.6} lin={:.6} hoopmin={:.4}",
                s.delta,
                s.stiffness(),
                linear_stiffness(tau),
                s.min_hoop_stress
            );
        }
    }
}
