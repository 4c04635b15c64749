use shellindent_theory::membrane::MembraneShell;
fn main() {
    let m = MembraneShell {
        tol: 1e-6,
        rho_inf: None,
    };
    let mut prev = m.solve_depth(2.0, None).unwrap();
    let mut d = 2.0;
    while d < 50.0 {
        d *= 1.1;
        prev = m.solve_depth(d, Some(&prev)).unwrap();
        println!(
            "{d:.3} nodes {} rounds {} F/Δ={}",
            prev.bvp.stats.nodes,
            prev.bvp.stats.rounds,
            prev.force / d
        );
    }
}
