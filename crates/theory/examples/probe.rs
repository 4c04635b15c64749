use shellindent_theory::membrane::MembraneShell;
use shellindent_theory::tension_field::TensionField;
fn main() {
    for tol in [1e-6, 1e-8] {
        let ft = TensionField {
            tol,
            ..Default::default()
        };
        let t0 = std::time::Instant::now();
        let mut prev = ft.solve_depth(2.6, None).unwrap();
        println!("first {:?}", t0.elapsed());
        let mut d = 2.6;
        while d < 1.1e4 {
            d *= 1.3;
            match ft.solve_depth(d, Some(&prev)) {
                Ok(s) => {
                    if d > 5000.0 || d < 4.0 || (d > 9.0 && d < 13.0) {
                        let (hi, ho) = s.tensile_hoop_minimum();
                        println!("Δ={d:.2} nodes {} F/Δ={:.7} LO/√Δ={:.7} LI√Δ={:.7} C/√Δ={:.7} hoop {hi:.2e} {ho:.2e}", s.bvp.stats.nodes, s.force/d, s.l_outer/d.sqrt(), s.l_inner*d.sqrt(), s.c/d.sqrt());
                    }
                    prev = s;
                }
                Err(e) => {
                    println!("{d}: {e}");
                    break;
                }
            }
        }
        println!("tol {tol:e} total {:?}", t0.elapsed());
        let m = MembraneShell { tol, rho_inf: None };
        let t0 = std::time::Instant::now();
        let r = m.sweep(
            &(0..200)
                .map(|i| 0.05 + (50.0 - 0.05) * i as f64 / 199.0)
                .collect::<Vec<_>>(),
        );
        println!(
            "membrane sweep ok {} {:?} last nodes {}",
            r.iter().filter(|x| x.is_ok()).count(),
            t0.elapsed(),
            r.last()
                .unwrap()
                .as_ref()
                .map(|s| s.bvp.stats.nodes)
                .unwrap_or(0)
        );
    }
}
