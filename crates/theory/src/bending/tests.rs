use super::*;

#[test]
fn explore() {
    for &tau in &[5.0, 52.5, 378.0, 3000.0] {
        let shell = BendingShell::new(tau, 0.3).unwrap();
        for &d in &[1e-3, 2e-3, 4.0] {
        let t = std::time::Instant::now();
        let s = shell.solve_depth(d, None, 1e-8);
        match s {
            Ok(s) => eprintln!("tau {tau} D {d}: F {} F/D {} lin {} rel {:e} nodes {} rounds {} minhoop {} at {} {:?}", s.force, s.stiffness(), linear_stiffness(tau), s.stiffness()/linear_stiffness(tau)-1.0, s.stats.nodes, s.stats.rounds, s.min_hoop_stress, s.min_hoop_at, t.elapsed()),
            Err(e) => eprintln!("tau {tau}: {e}"),
        }
        }
    }
}
