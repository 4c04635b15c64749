use shellindent_theory::stability::{self, base};
fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let (tau, d) = (a[0], a[1]);
    let b = stability::base_state(tau, d);
    println!(
        "base_state: {:?}",
        b.as_ref().map(|b| b.sol_nodes()).map_err(|e| e.to_string())
    );
    if let Ok(b) = b {
        for tol in [1e-9, 1e-8] {
            let r = base::solve_from(&b, tau, d, tol);
            println!("solve_from tol {tol}: {:?}", r.map(|b| b.sol_nodes()));
        }
    }
}
