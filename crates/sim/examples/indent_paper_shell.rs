//! Indents the paper's shell (E = 70 GPa, ν = 0.3, R = 1 m, t = 0.3 mm, p = 0.1 MPa,
//! τ ≈ 52.5) on the default cap mesh and prints F(δ) with solver statistics; optionally
//! writes VTU/PVD files.
//!
//! `cargo run -p shellindent-sim --release --example indent_paper_shell -- [depth_m] [steps] [out_dir]`

use clap::Parser;
use shellindent_sim::config::SimConfig;
use shellindent_sim::output::{write_pvd, write_vtu};
use shellindent_sim::run::{run, Progress};

/// Indents the paper's shell and prints F(δ) with solver statistics.
#[derive(Parser)]
struct Args {
    /// Final indentation depth δ (m); default that of `SimConfig::default()`.
    #[arg(value_parser = positive)]
    depth_m: Option<f64>,
    /// Load steps; default that of `SimConfig::default()`.
    #[arg(value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    steps: Option<u32>,
    /// Write step VTU files, a PVD index and the checkpoint into this folder.
    out_dir: Option<std::path::PathBuf>,
}

/// A finite number > 0.
fn positive(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(format!(
            "{v} is out of range: it must be a finite number > 0"
        )),
        Err(_) => Err(format!("{s:?} is not a number")),
    }
}

fn main() {
    let args = Args::parse();
    let mut cfg = SimConfig::default();
    if let Some(d) = args.depth_m {
        cfg.indent.depth = d;
    }
    if let Some(n) = args.steps {
        cfg.indent.steps = n as usize;
    }
    let out = args.out_dir;
    let s = &cfg.shell;
    let lp2 = s.pressure * s.radius.powi(3) / (s.young * s.thickness);
    let t0 = std::time::Instant::now();
    let mut pvd: Vec<(f64, String)> = Vec::new();
    if let Some(dir) = &out {
        let _ = std::fs::create_dir_all(dir);
    }
    println!(
        "{:>4} {:>10} {:>8} {:>12} {:>6} {:>5} {:>6} {:>7} {:>8}",
        "step", "delta[m]", "Delta", "F[N]", "iters", "shift", "stable", "solves", "time[s]"
    );
    let res = run(&cfg, None, &mut |p| match p {
        Progress::Setup { nodes, dofs } => println!("# nodes {nodes}, dofs {dofs}"),
        Progress::Solve { .. } | Progress::Cut { .. } => {}
        Progress::Step {
            result: r,
            model,
            checkpoint,
        } => {
            println!(
                "{:>4} {:>10.3e} {:>8.3} {:>12.5e} {:>6} {:>5} {:>6} {:>7} {:>8.1}",
                r.step,
                r.depth,
                r.depth * s.radius / lp2,
                r.force,
                r.stats.iterations,
                r.stats.shifts,
                r.stats.stable,
                r.solves,
                t0.elapsed().as_secs_f64()
            );
            if let Some(dir) = &out {
                let name = format!("step{:04}.vtu", r.step);
                if write_vtu(&dir.join(&name), model, &checkpoint.x).is_ok() {
                    pvd.push((r.depth, name));
                    let _ = write_pvd(&dir.join("run.pvd"), &pvd);
                }
                let _ = checkpoint.save(&dir.join("checkpoint.json"));
            }
        }
    });
    if let Err(e) = res {
        println!("run failed: {e}");
    }
}
