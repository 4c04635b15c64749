use shellindent_theory::membrane::MembraneShell;
use shellindent_theory::tension_field::TensionField;
fn main() {
    let axi: Vec<f64> = (0..200)
        .map(|i| 0.05 + (50.0 - 0.05) * i as f64 / 199.0)
        .collect();
    let r = MembraneShell::default().sweep(&axi);
    let (mut n, mut it, mut ro, mut fe) = (0, 0, 0, 0);
    for (k, s) in r.iter().enumerate() {
        let s = s.as_ref().unwrap();
        n += s.bvp.stats.nodes;
        it += s.bvp.stats.newton_iterations;
        ro += s.bvp.stats.rounds;
        fe += s.bvp.stats.function_evaluations;
        if k % 40 == 0 {
            println!("Δ={:.2} {:?}", s.delta, s.bvp.stats);
        }
    }
    println!("membrane: nodes {n} newton {it} rounds {ro} fevals {fe}");
    let ft: Vec<f64> = (0..200)
        .map(|i| 2.6 * (1000.0f64 / 2.6).powf(i as f64 / 199.0))
        .collect();
    let r = TensionField::default().sweep(&ft);
    let (mut n, mut it, mut ro, mut fe) = (0, 0, 0, 0);
    for (k, s) in r.iter().enumerate() {
        let s = s.as_ref().unwrap();
        n += s.bvp.stats.nodes;
        it += s.bvp.stats.newton_iterations;
        ro += s.bvp.stats.rounds;
        fe += s.bvp.stats.function_evaluations;
        if k % 40 == 0 {
            println!("Δ={:.2} {:?}", s.delta, s.bvp.stats);
        }
    }
    println!("ft: nodes {n} newton {it} rounds {ro} fevals {fe}");
}
