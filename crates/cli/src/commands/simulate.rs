//! `shellindent simulate`: the thin-shell simulation of an indented pressurized shell.

use anyhow::{bail, Context, Result};
use clap::Args;
use serde_json::json;
use shellindent_files::write_atomic;
use shellindent_sim::config::{ConfigError, SimConfig};
use shellindent_sim::output::{write_pvd, write_vtu};
use shellindent_sim::run::mesh_transfer::carry;
use shellindent_sim::run::respacing::{ends_its_step, respace};
use shellindent_sim::run::{run as run_sim, Checkpoint, Progress, RunError, StepResult};
use shellindent_sim::solver::NewtonStatus;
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
/// deeper from it when only [indent] depth and steps change, and another spacing renumbers
/// the recorded steps onto the new one (depths kept; every recorded step end but the last
/// must lie on a multiple of depth/steps; the files of step ends that become sub-steps go to
/// before_respace/); the [solver] controls may change on resume too. With `[symmetry] sectors = m` only one sector of an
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
    /// Start from the last state of the run in this folder (its checkpoint.json), carried
    /// onto this configuration's mesh and solved there at its depth, then go on to [indent]
    /// depth (mesh sequencing: the loading path walked on a coarse mesh, the fine mesh solved
    /// where it ends). The shells must agree ([shell], mesh geometry, cap_angle and edge,
    /// the indenter, the imperfection); the rows of force.csv and wrinkles.csv before the
    /// carried state are the other run's (mesh_transfer.json says which). A checkpoint in the
    /// output folder is resumed instead, unless --fresh.
    #[arg(long, value_name = "DIR")]
    pub from: Option<PathBuf>,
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
        let mut ck = ck;
        let continuing = (ck.config.indent != cfg.indent).then(|| ck.config.indent.clone());
        respace_recorded_steps(&mut ck, &cfg, &a.out)?;
        if ck.config.solver != cfg.solver {
            eprintln!(
                "the [solver] controls differ from the checkpoint's: the steps still to come use this configuration's"
            );
        }
        if let Some(before) = continuing {
            eprintln!(
                "continuing the run to δ = {} m in {} load steps (the checkpoint's: δ = {} m in {})",
                cfg.indent.depth, cfg.indent.steps, before.depth, before.steps
            );
        }
        // the last row's step number: a step reached in sub-steps has several rows
        let last = ck.steps.last();
        let inside = last
            .is_some_and(|s| s.step > 0 && !ends_its_step(s, cfg.indent.depth, cfg.indent.steps));
        eprintln!(
            "resuming {} load step {} of {}",
            if inside { "inside" } else { "after" },
            last.map(|s| s.step).unwrap_or(0),
            cfg.indent.steps
        );
        Some(ck)
    } else {
        None
    };
    // the run to carry onto this mesh (`--from`), where the folder holds no run to resume
    let from = match (&a.from, &resume) {
        (Some(dir), None) => {
            let p = dir.join("checkpoint.json");
            let ck = Checkpoint::load(&p).with_context(|| {
                format!(
                    "--from {}: cannot read its checkpoint {}",
                    dir.display(),
                    p.display()
                )
            })?;
            Some((dir.clone(), ck))
        }
        (Some(dir), Some(_)) => {
            eprintln!(
                "{} holds its own checkpoint: resuming it (--from {} ignored; pass --fresh to carry that run's state again)",
                ck_path.display(),
                dir.display()
            );
            None
        }
        (None, _) => None,
    };
    use std::io::IsTerminal;
    let tty = std::io::stderr().is_terminal();
    let total = cfg.indent.steps;
    // the ParaView index of the step ends already written (a resumed run adds to it)
    let mut pvd: Vec<(f64, String)> = resume
        .as_ref()
        .map(|ck| recorded_vtu(&ck.steps, &a.out))
        .unwrap_or_default();
    let mut io_error: Option<anyhow::Error> = None;
    let out = a.out.clone();
    // the inflated state's volume (the reference of the profiles' measures)
    let mut inflated_volume: Option<f64> = resume
        .as_ref()
        .and_then(|ck| ck.steps.first().map(|s| s.volume));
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
                    "simulate: step {step}/{total} δ = {depth:.5e} m, {kind}: {:?} after {} iterations (residual {:.2e}{}, {} shifts, {} factorizations: {}, {} CG iterations, energy change {:.3e} J){}{}{}",
                    stats.status,
                    stats.iterations,
                    stats.residual,
                    // a cut solve: what it did to the residual (whether it is continued)
                    if stats.status == NewtonStatus::MaxIterations {
                        format!(" from {:.2e}", stats.start_residual)
                    } else {
                        String::new()
                    },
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
            Progress::Cut {
                step,
                depth,
                cut,
                model,
                x,
                extrapolation,
            } => {
                if let Some(e) = extrapolation {
                    eprintln!(
                        "simulate: step {step}/{total} δ = {depth:.5e} m, cut {cut}: the next start extrapolated {}× along the last cut solve's motion (max move {:.2e}, energy change {:.3e} J)",
                        e.factor, e.max_move, e.energy_change
                    );
                }
                // the cut iterate's ring profile and spectrum: how a long descent changes
                // the pattern (the next solve goes on from it; it is no equilibrium)
                let tag = format!("{step:04}_cut{cut}");
                let r = shellindent_sim::tables::write_profiles_tagged(
                    &out,
                    &cfg,
                    model,
                    x,
                    depth,
                    inflated_volume.unwrap_or(f64::NAN),
                    &tag,
                );
                // and the iterate itself (the latest cut of the run; for the example
                // `state_modes DIR cut`)
                let state = json!({"step": step, "depth": depth, "cut": cut, "x": x});
                let r = r.map_err(anyhow::Error::from).and_then(|_| {
                    write_atomic(out.join("cut_state.json"), state.to_string().as_bytes())
                        .map_err(anyhow::Error::from)
                });
                if let Err(e) = r {
                    io_error = Some(e);
                }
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
                    inflated_volume = inflated;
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
    let result = match from {
        Some((dir, old)) => {
            let name = dir.display().to_string();
            match carry(&old, &cfg, &name, &mut observer) {
                Ok(c) => {
                    let r = c.checkpoint.steps.last();
                    let info = json!({
                        "from": name,
                        "step": r.map(|s| s.step),
                        "depth_m": r.map(|s| s.depth),
                        "rows_from_the_other_mesh": c.checkpoint.steps.len().saturating_sub(1),
                        "nodes_from": c.nodes.0,
                        "nodes": c.nodes.1,
                        "worst_barycentric_coordinate": c.transfer.worst_coordinate,
                    });
                    write_atomic(
                        a.out.join("mesh_transfer.json"),
                        serde_json::to_string_pretty(&info)?.as_bytes(),
                    )?;
                    if let Some(r) = r {
                        eprintln!(
                            "carried the state at δ = {:.5e} m (load step {}) of {name} ({} nodes) onto this mesh ({} nodes): F = {:.5e} N, m = {}, stable",
                            r.depth,
                            r.step,
                            c.nodes.0,
                            c.nodes.1,
                            r.force,
                            r.wrinkle_m.map(|m| m.to_string()).unwrap_or("-".into())
                        );
                    }
                    run_sim(&cfg, Some(c.checkpoint), &mut observer)
                }
                Err(e) => Err(e),
            }
        }
        None => run_sim(&cfg, resume, &mut observer),
    };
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
                    "last_stable_critical_eigenvalue_Pa_per_m": o.stable_critical_eigenvalue,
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

/// The ParaView entries (δ, file) of the recorded step ends whose `step_NNNN.vtu` is in `out`.
fn recorded_vtu(steps: &[StepResult], out: &std::path::Path) -> Vec<(f64, String)> {
    steps
        .iter()
        .enumerate()
        .filter(|(i, s)| steps.get(i + 1).is_none_or(|n| n.step != s.step))
        .map(|(_, s)| (s.depth, format!("step_{:04}.vtu", s.step)))
        .filter(|(_, name)| out.join(name).is_file())
        .collect()
}

/// A checkpoint resumed with another `[indent]` spacing: its recorded steps renumbered onto
/// the new one (`shellindent_sim::run::respacing`), the step files renamed to match and the
/// tables, the ParaView index and the checkpoint rewritten before any solve, so the folder is
/// consistent even if the run stops before its next step. One line where it cannot be done.
fn respace_recorded_steps(
    ck: &mut Checkpoint,
    cfg: &SimConfig,
    out: &std::path::Path,
) -> Result<()> {
    let plan = respace(&mut ck.steps, cfg.indent.depth, cfg.indent.steps)
        .map_err(|e| anyhow::anyhow!("{}: {e}", out.join("checkpoint.json").display()))?;
    if plan.is_identity() {
        return Ok(());
    }
    plan.move_step_files(out)
        .with_context(|| format!("renaming the step files in {}", out.display()))?;
    ck.config.indent = cfg.indent.clone();
    shellindent_sim::tables::write_force(&out.join("force.csv"), &ck.steps)?;
    shellindent_sim::tables::write_wrinkles(
        &out.join("wrinkles.csv"),
        cfg,
        &ck.steps,
        ck.onset.as_ref(),
    )?;
    write_pvd(&out.join("simulation.pvd"), &recorded_vtu(&ck.steps, out))?;
    ck.save(&out.join("checkpoint.json"))?;
    eprintln!(
        "re-spaced the recorded load steps onto {} steps of {:.6e} m: {} step ends renumbered, {} now sub-steps (their files in {})",
        cfg.indent.steps,
        cfg.indent.depth / cfg.indent.steps as f64,
        plan.renumbered.iter().filter(|(a, b)| a != b).count(),
        plan.demoted.len(),
        out.join(shellindent_sim::run::respacing::SUBSTEP_FOLDER).display()
    );
    Ok(())
}
