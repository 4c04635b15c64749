use super::*;

#[test]
fn explore() {
    let tau = 378.0;
    let shell = BendingShell::new(tau, 0.3).unwrap();
    let control = Control::Depth(1e-3);
    let problem = shell.problem(control);
    let g = shell.fresh_guess(control, &problem);
    for rounds in [4usize, 8, 12, 16] {
        let opt = Options { tol: 1e-8, max_rounds: rounds, max_nodes: 100000, ..Default::default() };
        let sol = solve(&problem, g.clone(), &opt).unwrap();
        eprintln!("rounds {rounds}: {:?} nodes {} F {:?} rms {:e}", sol.status, sol.x.len(), sol.p, sol.stats.max_rms_residual);
        let mut idx: Vec<usize> = (0..sol.rms_residuals.len()).collect();
        idx.sort_by(|&a, &b| sol.rms_residuals[b].total_cmp(&sol.rms_residuals[a]));
        for &i in idx.iter().take(4) { eprintln!("   x {:e} h {:e} rms {:e} y {:?}", sol.x[i], sol.x[i+1]-sol.x[i], sol.rms_residuals[i], &sol.y[i*5..i*5+5]); }
        let hist: Vec<usize> = (-12..3).map(|e| sol.x.iter().filter(|&&x| x >= 10f64.powi(e) && x < 10f64.powi(e+1)).count()).collect();
        eprintln!("   decades 1e-12..: {hist:?}");
    }
}
