//! Whether the last state of a sector run (`[symmetry] sectors = m`, m imposed) is stable
//! on the *whole* shell, against modes of every azimuthal number: the Cholesky factorization
//! of the whole shell's unshifted Hessian at the expanded state of the run's
//! `checkpoint.json` (the run itself certifies only the sector's reduced Hessian); with
//! `--eigen`, where it is not positive definite, the lowest eigenvalue and its mode's m.
//!
//! `cargo run -p shellindent-sim --release --example sector_whole_shell_stability -- RUN_DIR
//! [--eigen]`

use shellindent_sim::pure_m::sector_model;
use shellindent_sim::run::Checkpoint;
use shellindent_sim::solver::EnergyProblem;
use std::time::Instant;

fn fail(msg: String) -> ! {
    eprintln!("sector_whole_shell_stability: {msg}");
    std::process::exit(1);
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: sector_whole_shell_stability RUN_DIR [--eigen]";
    let (dir, eigen) = match args.len() {
        2 => (&args[1], false),
        3 if args[2] == "--eigen" => (&args[1], true),
        _ => fail(usage.into()),
    };
    let path = std::path::Path::new(dir).join("checkpoint.json");
    let ck = Checkpoint::load(&path)
        .unwrap_or_else(|e| fail(format!("cannot read {}: {e}", path.display())));
    let m = ck.config.symmetry.sectors;
    if m < 2 {
        fail(format!(
            "{}: not a sector run ([symmetry] sectors = {m}): its own certificate is the whole shell's",
            path.display()
        ));
    }
    let t0 = Instant::now();
    let (mut c, pole, _) = sector_model(&ck.config, m).unwrap_or_else(|e| fail(e));
    if ck.x.len() != c.full.x_ref.len() {
        fail(format!(
            "{}: a state of {} values, the sector mesh's whole shell has {}",
            path.display(),
            ck.x.len(),
            c.full.x_ref.len()
        ));
    }
    let last = ck.steps.last().unwrap_or_else(|| fail("no steps".into()));
    // the indenter as the run held it: the pole prescribed, or the tip at the last depth
    c.full.tip = shellindent_sim::run::sectors::tip_at(&ck.config, ck.z_inflated, last.depth);
    c.full.fixed[3 * pole + 2] = c.full.tip.is_none();
    c.refresh_constraints();
    let q = c.restrict(&ck.x);
    let s = c
        .full_stability(&q, eigen)
        .unwrap_or_else(|e| fail(format!("whole-shell stability: {e}")));
    let delta = shellindent_sim::tables::scales(&ck.config)
        .map(|sc| format!("{:.4}", sc.depth_to_dimensionless(last.depth)))
        .unwrap_or_default();
    println!(
        "step {} (Δ = {delta}, m imposed {m}, dominant m {:?}, {} sector / {} whole-shell nodes): stable on the whole shell {}{} ({:.0} s)",
        last.step,
        last.wrinkle_m,
        c.n_nodes(),
        c.full.n_nodes(),
        s.stable,
        s.lowest
            .map(|(l, mode)| format!(", lowest eigenvalue {l:.4e} Pa/m, its mode m = {mode:?}"))
            .unwrap_or_default(),
        t0.elapsed().as_secs_f64()
    );
}
