use shellindent_theory::energies::{energies, slaving};
use shellindent_theory::tension_field::TensionField;
fn main() {
    let ft = TensionField::default();
    let mut prev = None;
    for d in [5.0, 15.0, 100.0, 1000.0, 10000.0] {
        let s = ft.solve_depth(d, prev.as_ref()).unwrap();
        let e = energies(&s, 52.5, 0.3).unwrap();
        let h = 1e-4 * d;
        let sp = ft.solve_depth(d + h, Some(&s)).unwrap();
        let sm = ft.solve_depth(d - h, Some(&s)).unwrap();
        let gp = energies(&sp, 52.5, 0.3).unwrap().gas;
        let gm = energies(&sm, 52.5, 0.3).unwrap().gas;
        let dg = (gp - gm) / (2.0 * h);
        println!("Δ={d}: gas/Δ²={:.6} dUgas/dΔ/F={:.6} strain={:.4e} annulus={:.4e} m*={:.3} pref={:.4} S={:.3e} B={:.3e}", e.gas_over_delta_squared, dg/s.force, e.strain, e.strain_annulus, e.wrinkle_number, e.scaling_prefactor, e.stretch_coefficient, e.bend_coefficient);
        // slaving vs SI asymptotic
        let lo = s.l_outer;
        for xi in [0.25, 0.5, 0.75] {
            let r = xi * lo;
            let a = slaving(&s, r);
            let si = (36.0 - 84.0 / 5f64.sqrt()) * d * xi * xi.ln()
                + 9.0 * (7.0 - 3.0 * 5f64.sqrt()) * d * d * xi * xi * (1.0 - xi * xi).powi(2);
            print!(" ξ={xi}: A/Δ²={:.5} SI={:.5}", a / (d * d), si / (d * d));
        }
        println!();
        prev = Some(s);
    }
}
