//! The thin-shell simulator of `shellindent-sim`: a configuration (TOML text, or JSON from a
//! Python dict turned into TOML, both into the simulator's `SimConfig` with its defaults and
//! checks) run
//! through inflation and the indentation steps; F(δ) and the energies per load step in SI
//! units, with the wrinkle measurements (the rows of `wrinkles.csv`,
//! `shellindent_sim::tables`) and the onset of wrinkling. With an output folder, the files
//! of `shellindent simulate` are written as the run goes, each atomically and by the same
//! writers as the program's: force.csv, wrinkles.csv, profile_NNNN.csv and
//! spectrum_NNNN.csv, step_NNNN.vtu with simulation.pvd for ParaView, and summary.json at
//! the end (no checkpoint: a run here does not resume).

use super::Failure;
use shellindent_files::write_atomic;
use shellindent_sim::config::SimConfig;
use shellindent_sim::output::{write_pvd, write_vtu};
use shellindent_sim::run::{run, Progress, RunError, StepResult};
use shellindent_sim::tables::{
    wrinkle_rows, write_force, write_profiles, write_wrinkles, WrinkleRow,
};
use std::path::{Path, PathBuf};

/// The statistics of the simulator's last Newton solve of a load step.
#[derive(Debug, Clone, Default)]
pub struct NewtonStats {
    pub status: String,
    pub iterations: usize,
    /// Final residual max |g| over the free coordinates, relative to the force scale.
    pub residual: f64,
    pub shifts: usize,
    pub factorizations: usize,
    /// The unshifted Hessian positive definite at the final state.
    pub stable: bool,
    /// The load step that failed (for a failure), and its depth δ (m).
    pub step: usize,
    pub depth: f64,
}

fn newton(s: &shellindent_sim::solver::NewtonStats, step: usize, depth: f64) -> NewtonStats {
    NewtonStats {
        status: format!("{:?}", s.status),
        iterations: s.iterations,
        residual: s.residual,
        shifts: s.shifts,
        factorizations: s.factorizations,
        stable: s.stable,
        step,
        depth,
    }
}

/// A configuration: TOML text (from a file, named by `source` in messages) or JSON.
pub enum Config {
    Toml { text: String, source: String },
    Json(String),
}

/// The onset of wrinkling found along the path (`shellindent_sim::stability`).
#[derive(Debug, Clone)]
pub struct Onset {
    /// δ_c (m).
    pub depth: f64,
    /// Azimuthal number of the critical mode.
    pub m: Option<usize>,
    /// `interpolated` (a sign change of the lowest eigenvalue bracketed) or `extrapolated`.
    pub method: String,
    /// Whether the run switched branch along the critical mode.
    pub switched: bool,
    /// The last stable depth (m) and the first beyond it (m).
    pub stable_depth: f64,
    pub beyond_depth: f64,
}

/// One converged load step (step 0 is the inflation).
#[derive(Debug, Clone)]
pub struct Step {
    pub step: usize,
    /// δ (m).
    pub depth: f64,
    /// f (N).
    pub force: f64,
    /// Membrane and bending energies (J).
    pub membrane_energy: f64,
    pub bending_energy: f64,
    /// Enclosed (swept) volume (m³).
    pub volume: f64,
    pub newton: NewtonStats,
    /// Newton solves of the step (1 + increment halvings).
    pub solves: usize,
}

impl Step {
    fn of(s: &StepResult) -> Self {
        Step {
            step: s.step,
            depth: s.depth,
            force: s.force,
            membrane_energy: s.membrane_energy,
            bending_energy: s.bending_energy,
            volume: s.volume,
            newton: newton(&s.stats, s.step, s.depth),
            solves: s.solves,
        }
    }
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct Simulation {
    pub steps: Vec<Step>,
    /// The rows of `wrinkles.csv` (one per step with measurements: every step of a run).
    pub wrinkles: Vec<WrinkleRow>,
    pub onset: Option<Onset>,
    pub nodes: usize,
    pub dofs: usize,
    /// The resolved configuration (defaults filled in), as JSON.
    pub config: String,
    /// The files written (with an output folder).
    pub written: Vec<PathBuf>,
}

fn parse(config: Config) -> Result<SimConfig, Failure> {
    match config {
        Config::Toml { text, source } => SimConfig::from_toml_str(&text).map_err(|e| {
            // TOML errors draw the offending line over several lines: keep the location and
            // the message, on one line.
            let full = e.to_string();
            let lines: Vec<&str> = full
                .lines()
                .map(str::trim)
                .filter(|l| !l.is_empty())
                .collect();
            let msg = match lines.as_slice() {
                [first, .., last] => format!("{first} — {}", last.trim_start_matches('^').trim()),
                _ => full.clone(),
            };
            Failure::BadInput(format!("{source}: {msg}"))
        }),
        // Through TOML, so that a dict is read, checked and reported exactly as the file
        // with the same keys would be.
        Config::Json(json) => {
            let value: serde_json::Value = serde_json::from_str(&json)
                .map_err(|e| Failure::BadInput(format!("the configuration: {e}")))?;
            let text = toml::to_string(&value)
                .map_err(|e| Failure::BadInput(format!("the configuration: {e}")))?;
            SimConfig::from_toml_str(&text).map_err(|e| {
                let full = e.to_string();
                let last = full
                    .lines()
                    .map(str::trim)
                    .rfind(|l| !l.is_empty() && !l.starts_with('|') && !l.starts_with('^'));
                let what = last.unwrap_or(&full).trim_start_matches('^').trim();
                match key_at(&text, &full) {
                    Some(key) => Failure::BadInput(format!("the configuration: `{key}`: {what}")),
                    None => Failure::BadInput(format!("the configuration: {what}")),
                }
            })
        }
    }
}

/// The dotted key (`indent.steps`) at the line of `text` that a TOML error message names
/// ("... at line 2, column 9 ..."): the TOML was generated from a dict, so its lines mean
/// nothing to the user, the key does.
fn key_at(text: &str, message: &str) -> Option<String> {
    let after = message.split("line ").nth(1)?;
    let n: usize = after
        .split(|c: char| !c.is_ascii_digit())
        .next()?
        .parse()
        .ok()?;
    let lines: Vec<&str> = text.lines().collect();
    let line = lines.get(n.checked_sub(1)?)?.trim();
    if line.starts_with('[') {
        return Some(line.trim_matches(|c| c == '[' || c == ']').to_string());
    }
    let key = line.split('=').next()?.trim();
    let table = lines[..n - 1]
        .iter()
        .rev()
        .map(|l| l.trim())
        .find(|l| l.starts_with('['))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').to_string());
    Some(match table {
        Some(t) => format!("{t}.{key}"),
        None => key.to_string(),
    })
}

fn io(path: &Path, e: std::io::Error) -> Failure {
    Failure::BadInput(format!("cannot write {}: {e}", path.display()))
}

/// Writes the per-step outputs of `shellindent simulate` into `out`.
struct Writer {
    out: PathBuf,
    cfg: SimConfig,
    pvd: Vec<(f64, String)>,
    written: Vec<PathBuf>,
}

impl Writer {
    fn step(
        &mut self,
        result: &StepResult,
        model: &shellindent_sim::model::ShellModel,
        checkpoint: &shellindent_sim::run::Checkpoint,
    ) -> Result<(), Failure> {
        let name = format!("step_{:04}.vtu", result.step);
        let vtu = self.out.join(&name);
        write_vtu(&vtu, model, &checkpoint.x).map_err(|e| io(&vtu, e))?;
        self.pvd.retain(|(_, n)| n != &name);
        self.pvd.push((result.depth, name));
        let pvd = self.out.join("simulation.pvd");
        write_pvd(&pvd, &self.pvd).map_err(|e| io(&pvd, e))?;
        let csv = self.out.join("force.csv");
        write_force(&csv, &checkpoint.steps).map_err(|e| io(&csv, e))?;
        let table = self.out.join("wrinkles.csv");
        write_wrinkles(
            &table,
            &self.cfg,
            &checkpoint.steps,
            checkpoint.onset.as_ref(),
        )
        .map_err(|e| Failure::BadInput(e.to_string()))?; // the message names the file
        let inflated = checkpoint.steps.first().map(|s| s.volume);
        write_profiles(
            &self.out,
            &self.cfg,
            model,
            &checkpoint.x,
            result,
            inflated.unwrap_or(f64::NAN),
        )
        .map_err(|e| Failure::BadInput(e.to_string()))?;
        let rings = [
            format!("profile_{:04}.csv", result.step),
            format!("spectrum_{:04}.csv", result.step),
        ]
        .map(|n| self.out.join(n));
        for p in [vtu, pvd, csv, table].into_iter().chain(rings) {
            if !self.written.contains(&p) {
                self.written.push(p);
            }
        }
        Ok(())
    }
}

/// Run the simulation of `config`, calling `progress(step, steps, δ, f)` after each
/// converged load step; with `out`, write the files of `shellindent simulate` there.
pub fn simulate(
    config: Config,
    out: Option<&Path>,
    progress: &mut dyn FnMut(usize, usize, f64, f64),
) -> Result<Simulation, Failure> {
    let cfg = parse(config)?;
    let config_json = serde_json::to_string(&cfg)
        .map_err(|e| Failure::BadInput(format!("the configuration: {e}")))?;
    let mut writer = match out {
        Some(dir) => {
            std::fs::create_dir_all(dir).map_err(|e| {
                Failure::BadInput(format!("cannot create the folder {}: {e}", dir.display()))
            })?;
            Some(Writer {
                out: dir.to_path_buf(),
                cfg: cfg.clone(),
                pvd: vec![],
                written: vec![],
            })
        }
        None => None,
    };
    let total = cfg.indent.steps;
    let (mut nodes, mut dofs) = (0, 0);
    let mut write_error: Option<Failure> = None;
    let mut observer = |p: Progress<'_>| match p {
        Progress::Setup { nodes: n, dofs: d } => {
            nodes = n;
            dofs = d;
        }
        // a cut solve's iterate is no equilibrium: nothing for the Python side to record
        Progress::Solve { .. } | Progress::Cut { .. } => {}
        Progress::Step {
            result,
            model,
            checkpoint,
        } => {
            if let (Some(w), None) = (writer.as_mut(), &write_error) {
                if let Err(e) = w.step(result, model, checkpoint) {
                    write_error = Some(e);
                }
            }
            progress(result.step, total, result.depth, result.force);
        }
    };
    let result = run(&cfg, None, &mut observer);
    if let Some(e) = write_error {
        return Err(e);
    }
    let mut written = writer.map(|w| w.written).unwrap_or_default();
    if let Some(dir) = out {
        let summary = match &result {
            Ok(res) => serde_json::json!({
                "version": env!("CARGO_PKG_VERSION"),
                "status": "converged",
                "config": cfg,
                "steps": res.steps,
            }),
            Err(e) => serde_json::json!({
                "version": env!("CARGO_PKG_VERSION"),
                "status": "failed",
                "error": e.to_string(),
                "config": cfg,
            }),
        };
        let path = dir.join("summary.json");
        let text = serde_json::to_string_pretty(&summary)
            .map_err(|e| Failure::BadInput(format!("summary.json: {e}")))?;
        write_atomic(&path, text.as_bytes()).map_err(|e| io(&path, e))?;
        written.push(path);
    }
    match result {
        Ok(res) => Ok(Simulation {
            steps: res.steps.iter().map(Step::of).collect(),
            wrinkles: wrinkle_rows(&cfg, &res.steps, res.onset.as_ref()),
            onset: res.onset.as_ref().map(|o| Onset {
                depth: o.depth,
                m: o.m,
                method: o.method.clone(),
                switched: o.switched,
                stable_depth: o.stable_depth,
                beyond_depth: o.beyond_depth,
            }),
            nodes,
            dofs,
            config: config_json,
            written,
        }),
        Err(RunError::Config(e)) => Err(Failure::BadInput(e.to_string())),
        Err(RunError::Solver {
            step, depth, stats, ..
        }) => Err(Failure::SimulationFailed {
            message: format!(
                "the simulation did not converge at load step {step} (δ = {depth} m): {:?} after {} Newton iterations, residual {:.2e}",
                stats.status, stats.iterations, stats.residual
            ),
            stats: newton(&stats, step, depth),
        }),
        Err(e) => Err(Failure::NotConverged {
            message: format!("the simulation failed: {e}"),
            depth: None,
            stats: None,
        }),
    }
}
