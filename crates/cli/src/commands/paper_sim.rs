//! `shellindent paper --sim DIR`: the simulated points of figs. 2–4 read from the outputs of
//! `shellindent simulate` (a run folder, or a folder of run folders).
//!
//! * fig. 2: `L_I/ℓ_p` and `L_O/ℓ_p` against Δ at every wrinkled load step, from the
//!   amplitude envelope (`A ≥ 0.1 max A`) and from the sign of the azimuthally averaged hoop
//!   stress (`σ̄_θθ < 0`), as `wrinkles.csv` defines them;
//! * fig. 3: `F/(pℓ_p²)` against Δ at every load step;
//! * fig. 4: the sections `ζ/δ` against `r/(δR)^{1/2}` of the last load step, through a
//!   trough (drawn at r < 0) and a crest (r > 0), as the paper draws them.
//!
//! A run that never wrinkled gives its force points and a note saying so (with the largest
//! Δ it reached and the onset of the axisymmetric model with bending at its τ).

use super::paper::overlay::SimPoint;
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

/// The run folders under `dir` (itself, or its sub-folders holding `wrinkles.csv`).
fn run_folders(dir: &Path) -> Result<Vec<PathBuf>> {
    if dir.join("wrinkles.csv").is_file() {
        return Ok(vec![dir.to_path_buf()]);
    }
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("cannot read the simulation folder {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.join("wrinkles.csv").is_file())
        .collect();
    out.sort();
    if out.is_empty() {
        bail!(
            "{}: no simulation run here (a run folder of `shellindent simulate` holds wrinkles.csv)",
            dir.display()
        );
    }
    Ok(out)
}

/// A CSV with a header, as columns by name.
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .unwrap_or("")
            .split(',')
            .map(|s| s.trim().to_string())
            .collect();
        let rows = lines
            .filter(|l| !l.trim().is_empty())
            .map(|l| l.split(',').map(|s| s.trim().to_string()).collect())
            .collect();
        Ok(Table { header, rows })
    }
    /// Column `name` of row `i`, if present and a finite number.
    fn get(&self, i: usize, name: &str) -> Option<f64> {
        let c = self.header.iter().position(|h| h == name)?;
        self.rows
            .get(i)?
            .get(c)?
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
    }
}

/// The simulated points of all runs under `dir`.
pub fn points(dir: &Path) -> Result<Vec<SimPoint>> {
    let mut out = vec![];
    for run in run_folders(dir)? {
        out.extend(run_points(&run)?);
    }
    Ok(out)
}

fn run_points(run: &Path) -> Result<Vec<SimPoint>> {
    let summary_path = run.join("summary.json");
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(&summary_path)
            .with_context(|| format!("cannot read {}", summary_path.display()))?,
    )
    .with_context(|| format!("{} is not JSON", summary_path.display()))?;
    let tau = summary["scales"]["tau"].as_f64();
    let radius = summary["config"]["shell"]["radius"].as_f64();
    let (Some(tau), Some(radius)) = (tau, radius) else {
        bail!(
            "{}: no scales (τ) or shell radius: not a summary of a pressurized run",
            summary_path.display()
        );
    };
    let label = format!("τ = {tau:.1}");
    let w = Table::read(&run.join("wrinkles.csv"))?;
    let mut pts = vec![];
    let point = |figure: &str, label: String, x: f64, y: f64| SimPoint {
        figure: figure.into(),
        label,
        x,
        y,
    };
    let mut last_wrinkled = None;
    let mut delta_max: f64 = 0.0;
    for i in 0..w.rows.len() {
        let Some(d) = w.get(i, "Delta") else { continue };
        delta_max = delta_max.max(d);
        if d <= 0.0 {
            continue;
        }
        if let Some(f) = w.get(i, "F") {
            pts.push(point("fig3", label.clone(), d, f));
        }
        let env = (w.get(i, "L_I envelope/l_p"), w.get(i, "L_O envelope/l_p"));
        if let (Some(li), Some(lo)) = env {
            pts.push(point("fig2", format!("{label}, envelope"), d, li));
            pts.push(point("fig2", format!("{label}, envelope"), d, lo));
            last_wrinkled = Some(i);
        }
        if let (Some(li), Some(lo)) = (w.get(i, "L_I hoop/l_p"), w.get(i, "L_O hoop/l_p")) {
            if env.0.is_some() {
                pts.push(point("fig2", format!("{label}, σ̄_θθ < 0"), d, li));
                pts.push(point("fig2", format!("{label}, σ̄_θθ < 0"), d, lo));
            }
        }
    }
    let Some(i) = last_wrinkled else {
        let onset = shellindent_theory::bending::BendingShell::new(tau, 0.3)
            .ok()
            .and_then(|m| m.onset(1e-8).ok())
            .map(|s| {
                format!(
                    "; the hoop stress of the axisymmetric model turns compressive at Δ = {:.3}",
                    s.delta_c
                )
            })
            .unwrap_or_default();
        eprintln!(
            "note: the run {} never wrinkled (no loss of stability up to Δ = {delta_max:.3}{onset}): its force points only",
            run.display()
        );
        return Ok(pts);
    };
    let step = w.get(i, "step").unwrap_or(0.0) as usize;
    let depth = w.get(i, "depth (m)").unwrap_or(0.0);
    let delta = w.get(i, "Delta").unwrap_or(0.0);
    let prof = Table::read(&run.join(format!("profile_{step:04}.csv")))?;
    let scale = (depth * radius).sqrt();
    let sec = format!("{label}, Δ = {delta:.1}");
    for k in 0..prof.rows.len() {
        let (Some(r), Some(c), Some(t)) = (
            prof.get(k, "r (m)"),
            prof.get(k, "crest zeta/delta"),
            prof.get(k, "trough zeta/delta"),
        ) else {
            continue;
        };
        pts.push(point("fig4", format!("{sec}, crest"), r / scale, c));
        pts.push(point("fig4", format!("{sec}, trough"), -r / scale, t));
    }
    Ok(pts)
}
