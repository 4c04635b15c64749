//! `shellindent simulate`: the thin-shell simulation of an indented pressurized shell.

use anyhow::{bail, Context, Result};
use clap::Args;
use serde_json::json;
use shellindent_files::write_atomic;
use shellindent_sim::config::{ConfigError, SimConfig};
use shellindent_sim::output::{write_pvd, write_vtu};
use shellindent_sim::run::{run as run_sim, Checkpoint, Progress, RunError};
use std::path::PathBuf;

/// Simulate the inflation and point indentation of a thin elastic shell (geometrically
/// nonlinear Kirchhoff–Love shell on a triangle mesh), from a TOML configuration in SI
/// units (unknown keys are rejected; missing ones take the paper's shell: E = 70 GPa,
/// ν = 0.3, R = 1 m, t = 0.3 mm, p = 0.1 MPa).
///
/// Writes into the output folder: force.csv (F(δ) per load step, N and m), wrinkles.csv
/// (per load step: F and Δ, the dominant azimuthal number m, the wrinkle amplitude, the
/// wrinkled zone L_I, L_O from the amplitude envelope and from the sign of the averaged
/// hoop stress, the stretching/bending/gas energies, the lowest Hessian eigenvalue; SI and
/// dimensionless), profile_NNNN.csv and spectrum_NNNN.csv (per ring: deflection, envelope,
/// crest and trough sections ζ/δ, hoop stress; azimuthal amplitudes), summary.json
/// (resolved configuration, version, onset of wrinkling Δ_c and m_c, solver statistics),
/// step_NNNN.vtu with a simulation.pvd index for ParaView, and checkpoint.json, from which
/// an interrupted run resumes at its last converged load step. A finished run continues
/// deeper from it when only [indent] depth and steps change (the next step's target must lie
/// beyond the last recorded depth); the [solver] controls may change on resume too. With `[symmetry] sectors = m` only one sector of an
/// m-fold symmetric mesh is solved (m imposed: only azimuthal numbers that are multiples of m
/// exist; about 1/m of the whole shell's cost per Newton iteration), the pattern seeded with
/// m until it persists (the onset, method "sector seed"), "stable" meaning stable within
/// the m-symmetric states; the outputs are the whole shell's.
#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// The configuration (TOML).
    pub config: PathBuf,
    /// Output folder (created if missing).
    #[arg(long, default_value = "out/simulate")]
    pub out: PathBuf,
    /// Ignore a checkpoint in the output folder and start afresh.
    #[arg(long)]
    pub fresh: bool,
}

/// A configuration error as one line. TOML errors draw the offending line over several
/// lines: keep the location and the message.
pub fn config_error_line(e: &ConfigError) -> String {
    let full = e.to_string();
    let lines: Vec<&str> = full
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    if lines.len() > 1 {
        format!(
            "{} — {}",
            lines[0],
            lines[lines.len() - 1].trim_start_matches('^').trim()
        )
    } else {
        full
    }
}

pub fn run(a: SimulateArgs) -> Result<()> {
    let text = std::fs::read_to_string(&a.config)
        .with_context(|| format!("cannot read the configuration {}", a.config.display()))?;
    let cfg = SimConfig::from_toml_str(&text)
        .map_err(|e| anyhow::anyhow!("{}: {}", a.config.display(), config_error_line(&e)))?;
    crate::output::prepare_folder(&a.out)?;
    let ck_path = a.out.join("checkpoint.json");
    let resume = if !a.fresh && ck_path.exists() {
        let ck = Checkpoint::load(&ck_path)
            .with_context(|| format!("cannot read the checkpoint {}", ck_path.display()))?;
        if !cfg.continues(&ck.config) {
            bail!(
                "{} holds a run of another configuration (on resume only [indent] depth and steps and the [solver] controls may change): pass --fresh to start again, or another --out",
                ck_path.display()
            );
        }
        if ck.config.solver != cfg.solver {
            eprintln!(
                "the [solver] controls differ from the checkpoint's: the steps still to come use this configuration's"
            );
        }
        if ck.config.indent != cfg.indent {
            eprintln!(
                "continuing the run to δ = {} m in {} load steps (the checkpoint's: δ = {} m in {})",
                cfg.indent.depth, cfg.indent.steps, ck.config.indent.depth, ck.config.indent.steps
            );
        }
        // the last row's step number: a step reached in sub-steps has several rows
        eprintln!(
            "resuming after load step {} of {}",
            ck.steps.last().map(|s| s.step).unwrap_or(0),
            cfg.indent.steps
        );
        Some(ck)
    } else {
        None
    };
    use std::io::IsTerminal;
    let tty = std::io::stderr().is_terminal();
    let total = cfg.indent.steps;
    let mut pvd: Vec<(f64, String)> = vec![];
    let mut io_error: Option<anyhow::Error> = None;
    let out = a.out.clone();
    let mut observer = |p: Progress<'_>| {
        if io_error.is_some() {
            return;
        }
        match p {
            Progress::Setup { nodes, dofs } => {
                if tty {
                    eprintln!("mesh: {nodes} nodes, {dofs} degrees of freedom");
                }
            }
            Progress::Solve {
                step,
                depth,
                kind,
                stats,
                lowest_eigenvalue,
            } => {
                // one line per Newton solve: what a long run is doing
                eprintln!(
                    "simulate: step {step}/{total} δ = {depth:.5e} m, {kind}: {:?} after {} iterations (residual {:.2e}, {} shifts, {} factorizations: {}, {} CG iterations, energy change {:.3e} J){}{}{}",
                    stats.status,
                    stats.iterations,
                    stats.residual,
                    stats.shifts,
                    stats.factorizations,
                    stats.causes,
                    stats.cg_iterations,
                    stats.energy_change,
                    if stats.pin_force > 0.0 {
                        format!(", phase pinned (multiplier force {:.2e})", stats.pin_force)
                    } else {
                        String::new()
                    },
                    match (stats.stable, stats.stable_only_pinned) {
                        (true, false) => ", stable",
                        (true, true) => ", stable with the phase pinned (indefinite along the rotation only)",
                        _ => ", not stable",
                    },
                    lowest_eigenvalue
                        .map(|l| format!(", lowest eigenvalue {l:.3e} Pa/m"))
                        .unwrap_or_default()
                );
            }
            Progress::Step {
                result,
                model,
                checkpoint,
            } => {
                let name = format!("step_{:04}.vtu", result.step);
                let r = (|| -> Result<()> {
                    // The simulator's writers are atomic (shellindent_files).
                    write_vtu(&out.join(&name), model, &checkpoint.x)?;
                    pvd.retain(|(_, n)| n != &name);
                    pvd.push((result.depth, name.clone()));
                    write_pvd(&out.join("simulation.pvd"), &pvd)?;
                    shellindent_sim::tables::write_force(
                        &out.join("force.csv"),
                        &checkpoint.steps,
                    )?;
                    shellindent_sim::tables::write_wrinkles(
                        &out.join("wrinkles.csv"),
                        &cfg,
                        &checkpoint.steps,
                        checkpoint.onset.as_ref(),
                    )?;
                    let inflated = checkpoint.steps.first().map(|s| s.volume);
                    shellindent_sim::tables::write_profiles(
                        &out,
                        &cfg,
                        model,
                        &checkpoint.x,
                        result,
                        inflated.unwrap_or(f64::NAN),
                    )?;
                    checkpoint.save(&out.join("checkpoint.json"))?;
                    Ok(())
                })();
                if let Err(e) = r {
                    io_error = Some(e);
                }
                if tty {
                    eprint!(
                        "\rsimulate: load step {}/{total}, δ = {:.4e} m, F = {:.4e} N ",
                        result.step, result.depth, result.force
                    );
                    if result.step == total {
                        eprintln!();
                    }
                }
            }
        }
    };
    let result = run_sim(&cfg, resume, &mut observer);
    if let Some(e) = io_error {
        return Err(e);
    }
    let summary_path = a.out.join("summary.json");
    match result {
        Ok(res) => {
            let sc = shellindent_sim::tables::scales(&cfg);
            let onset = res.onset.as_ref().map(|o| {
                json!({
                    "depth_m": o.depth,
                    "Delta_c": sc.map(|c| c.depth_to_dimensionless(o.depth)),
                    "m_c": o.m,
                    "method": o.method,
                    "switched_branch": o.switched,
                    "last_stable_depth_m": o.stable_depth,
                    "last_stable_eigenvalue_Pa_per_m": o.stable_eigenvalue,
                    "beyond_depth_m": o.beyond_depth,
                    "beyond_eigenvalue_Pa_per_m": o.beyond_eigenvalue,
                })
            });
            let summary = json!({
                "version": env!("CARGO_PKG_VERSION"),
                "status": "converged",
                "config": cfg,
                "scales": sc.map(|c| json!({"l_p_m": c.l_p, "tau": c.tau, "stretching_N_per_m": c.stretching, "bending_N_m": c.bending})),
                "onset": onset,
                "steps": res.steps,
            });
            write_atomic(
                &summary_path,
                serde_json::to_string_pretty(&summary)?.as_bytes(),
            )?;
            crate::output::line(a.out.join("force.csv").display())?;
            crate::output::line(a.out.join("simulation.pvd").display())?;
            crate::output::line(summary_path.display())?;
            Ok(())
        }
        Err(e) => {
            let summary = json!({
                "version": env!("CARGO_PKG_VERSION"),
                "status": "failed",
                "error": e.to_string(),
                "config": cfg,
            });
            write_atomic(
                &summary_path,
                serde_json::to_string_pretty(&summary)?.as_bytes(),
            )?;
            match e {
                RunError::Solver {
                    step,
                    depth,
                    stats,
                    lowest_eigenvalue,
                } => bail!(
                    "the simulation did not converge at load step {step} (δ = {depth} m): {stats:?}{}; the converged steps are kept in {} and a rerun resumes from the last one",
                    lowest_eigenvalue
                        .map(|l| format!(", lowest Hessian eigenvalue {l:e} Pa/m"))
                        .unwrap_or_default(),
                    a.out.display()
                ),
                other => Err(other.into()),
            }
        }
    }
}
