//! `shellindent paper --sim DIR`: the simulated points of figs. 2–4 read from the outputs of
//! `shellindent simulate`.
//!
//! `DIR` is one run folder (it holds `wrinkles.csv`), or a folder whose sub-folders are run
//! folders (one level down, e.g. `runs/tau26`, `runs/tau52`, `runs/tau177`, `runs/tau378`,
//! as the README's "Reproducing the paper's series" writes them). Each run is identified by
//! the τ and t/R of its `summary.json`; the paper's four series (τ = 26.2, 52.5 with
//! t/R = 3·10⁻⁴; 177 with 2·10⁻³; 378 with 10⁻³) get the paper's marker shapes, any other
//! run the next shape in turn. A paper series with no run is named in a note.
//!
//! * fig. 2: `L_I/ℓ_p` and `L_O/ℓ_p` against Δ at every wrinkled load step, from the
//!   amplitude envelope (the band about its maximum where `A ≥ 0.1 max A`, coloured; only
//!   where the largest envelope exceeds twice that of the inflated state, the mesh's imprint;
//!   recomputed from each step's `profile_NNNN.csv` by `shellindent_sim::wrinkles`, so runs
//!   of older binaries are drawn by today's definition) and from the sign of the azimuthally
//!   averaged hoop stress (`σ̄_θθ < 0` between the first ring and the edge band, grey, the
//!   same shape; also recomputed from the profile), as `wrinkles.csv` defines them;
//! * fig. 3: `F/(pℓ_p²)` against Δ at every load step;
//! * fig. 4: the sections `ζ/δ` against `r/(δR)^{1/2}` through a trough (drawn at r < 0)
//!   and a crest (r > 0), as the paper draws them, at the wrinkled steps nearest the paper's
//!   depths (Δ = 6.1 and 15 at τ = 52.5, 90.3 at τ = 26.2; within 3 %), and at the last
//!   wrinkled step of a run that has none of them.
//!
//! A run that never wrinkled gives its force points and a note saying so, with the largest
//! Δ it reached and the onset of the linear stability theory at its τ.

use super::paper::overlay::SimPoint;
use anyhow::{bail, Context, Result};
use shellindent_figure::{Colour, MarkerShape};
use std::path::{Path, PathBuf};

/// One of the paper's simulated series (figs. 2 and 3 captions).
struct PaperSeries {
    tau: f64,
    t_over_r: f64,
    shape: MarkerShape,
    colour: Colour,
    /// the example configuration that reproduces it
    example: &'static str,
    /// the depths of its fig. 4 sections
    sections: &'static [f64],
}

/// The paper's four series, with the shapes and colours of its fig. 2.
const PAPER_SERIES: [PaperSeries; 4] = [
    PaperSeries {
        tau: 26.2,
        t_over_r: 3e-4,
        shape: MarkerShape::Triangle,
        colour: Colour::VERMILLION,
        example: "examples/paper_tau26.toml",
        sections: &[90.3],
    },
    PaperSeries {
        tau: 52.5,
        t_over_r: 3e-4,
        shape: MarkerShape::Square,
        colour: Colour::GREEN,
        example: "examples/paper_tau52.toml",
        sections: &[6.1, 15.0],
    },
    PaperSeries {
        tau: 177.0,
        t_over_r: 2e-3,
        shape: MarkerShape::Circle,
        colour: Colour::BLUE,
        example: "examples/paper_tau177.toml",
        sections: &[],
    },
    PaperSeries {
        tau: 378.0,
        t_over_r: 1e-3,
        shape: MarkerShape::Diamond,
        colour: Colour::PURPLE,
        example: "examples/paper_tau378.toml",
        sections: &[],
    },
];

/// The paper series of (τ, t/R), if any (τ within 1 %, t/R within 5 %: the paper rounds).
fn paper_series(tau: f64, t_over_r: f64) -> Option<usize> {
    PAPER_SERIES.iter().position(|s| {
        (tau / s.tau - 1.0).abs() < 0.01 && (t_over_r / s.t_over_r - 1.0).abs() < 0.05
    })
}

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
            "{}: no simulation run here or in its sub-folders (a run folder of `shellindent simulate` holds wrinkles.csv)",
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

/// What a run's `summary.json` says about it.
struct RunInfo {
    tau: f64,
    /// ℓ_p \[m\]
    l_p: f64,
    radius: f64,
    t_over_r: f64,
    /// a whole sphere on a point support (its δ is the approach of the two poles)
    sphere: bool,
    /// stability tracking was on (a run without it cannot find the onset)
    tracked: bool,
    /// `[symmetry] sectors`: m imposed (only multiples of it exist), 0 for the whole shell
    sectors: usize,
}

/// The run's configuration, from `summary.json` (a finished run) or else `checkpoint.json`
/// (a run in progress or interrupted: its rows so far are drawn), with τ from its shell.
fn run_info(run: &Path) -> Result<RunInfo> {
    let summary_path = run.join("summary.json");
    let path = if summary_path.is_file() {
        summary_path
    } else {
        let ck = run.join("checkpoint.json");
        if !ck.is_file() {
            bail!(
                "{}: neither summary.json nor checkpoint.json: not the folder of a `shellindent simulate` run",
                run.display()
            );
        }
        eprintln!(
            "note: {} has no summary.json (a run in progress or interrupted): its configuration is read from checkpoint.json, its load steps so far are drawn",
            run.display()
        );
        ck
    };
    let doc: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {}", path.display()))?,
    )
    .with_context(|| format!("{} is not JSON", path.display()))?;
    let cfg = &doc["config"];
    let shell = &cfg["shell"];
    let value = |key: &str| shell[key].as_f64();
    let (Some(young), Some(poisson), Some(thickness), Some(radius), Some(pressure)) = (
        value("young"),
        value("poisson"),
        value("thickness"),
        value("radius"),
        value("pressure"),
    ) else {
        bail!(
            "{}: no [shell] young, poisson, thickness, radius and pressure in its configuration",
            path.display()
        );
    };
    let scales = shellindent_theory::Scales::new(shellindent_theory::Shell {
        young,
        thickness,
        radius,
        poisson,
        pressure,
    })
    .map_err(|e| {
        anyhow::anyhow!(
            "{}: not a pressurized shell the figures can scale ({e})",
            path.display()
        )
    })?;
    let mesh = &cfg["mesh"];
    let sphere = mesh["geometry"].as_str() == Some("sphere")
        || mesh["cap_angle"]
            .as_f64()
            .is_some_and(|a| a >= std::f64::consts::PI - 1e-9);
    Ok(RunInfo {
        tau: scales.tau,
        l_p: scales.l_p,
        radius,
        t_over_r: thickness / radius,
        sphere,
        tracked: cfg["stability"]["track"].as_bool().unwrap_or(true),
        sectors: cfg["symmetry"]["sectors"].as_u64().unwrap_or(0) as usize,
    })
}

/// The simulated points of all runs under `dir`, with a note on stderr for each of the
/// paper's series that has no run there.
pub fn points(dir: &Path) -> Result<Vec<SimPoint>> {
    let mut out = vec![];
    let mut found = [false; PAPER_SERIES.len()];
    let mut others = 0;
    let runs: Vec<(PathBuf, RunInfo)> = run_folders(dir)?
        .into_iter()
        .map(|r| run_info(&r).map(|i| (r, i)))
        .collect::<Result<_>>()?;
    // the same series twice: the legend names the folders
    let key = |i: &RunInfo| (format!("{:.1}", i.tau), format!("{:.0e}", i.t_over_r));
    for (run, info) in runs.iter() {
        let show_name = runs.iter().filter(|(_, j)| key(j) == key(info)).count() > 1;
        let (run, info) = (run.clone(), info);
        let series = paper_series(info.tau, info.t_over_r);
        let (look, sections): ((MarkerShape, Colour), &[f64]) = match series {
            Some(k) => {
                found[k] = true;
                let s = &PAPER_SERIES[k];
                ((s.shape, s.colour), s.sections)
            }
            None => {
                others += 1;
                let shapes = [
                    MarkerShape::Circle,
                    MarkerShape::Square,
                    MarkerShape::Triangle,
                    MarkerShape::Diamond,
                ];
                ((shapes[others % 4], Colour::palette(3 + others)), &[])
            }
        };
        if info.sectors >= 2 {
            eprintln!(
                "note: the run {} is a sector run ([symmetry] sectors = {}): its wrinkle number is imposed, only multiples of {} exist in it",
                run.display(),
                info.sectors,
                info.sectors
            );
        }
        if info.sphere {
            eprintln!(
                "note: the run {} is a whole sphere on a point support: its δ is the approach of the two poles, each of which is indented by about half of it (mirror symmetry), so its points lie at about twice the Δ of one indentation; the paper's examples use a hemisphere clamped at the equator",
                run.display()
            );
        }
        out.extend(run_points(&run, show_name, info, look, sections)?);
    }
    for (s, _) in PAPER_SERIES.iter().zip(found).filter(|(_, f)| !f) {
        eprintln!(
            "note: no run of the paper's series τ = {}, t/R = {:e} under {} (`shellindent simulate {}` makes one): the figures have no simulated points for it",
            s.tau,
            s.t_over_r,
            dir.display(),
            s.example
        );
    }
    Ok(out)
}

/// The wrinkled zones (L_I, L_O) \[m\] of step `step` from its profile CSV, if the file is
/// there: by the envelope and by the averaged hoop stress, each by the simulator's rule of
/// today (`shellindent_sim::wrinkles`).
fn profile_zones(run: &Path, step: Option<f64>) -> Result<Option<(Zone, Zone)>> {
    let Some(step) = step else { return Ok(None) };
    let path = run.join(format!("profile_{:04}.csv", step as usize));
    if !path.is_file() {
        return Ok(None);
    }
    let prof = Table::read(&path)?;
    let column = |name: &str| -> Vec<(f64, f64)> {
        (0..prof.rows.len())
            .filter_map(|k| Some((prof.get(k, "r (m)")?, prof.get(k, name)?)))
            .collect()
    };
    Ok(Some((
        shellindent_sim::wrinkles::envelope_zone(&column("envelope (m)")),
        shellindent_sim::wrinkles::hoop_zone(&column("hoop stress (N/m)")),
    )))
}

/// A zone (L_I, L_O), if there is one.
type Zone = Option<(f64, f64)>;

fn run_points(
    run: &Path,
    show_name: bool,
    info: &RunInfo,
    look: (MarkerShape, Colour),
    paper_sections: &[f64],
) -> Result<Vec<SimPoint>> {
    let tau = info.tau;
    // the folder's name in a label: the figure markup's characters escaped
    let name: String = run
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
        .chars()
        .flat_map(|c| match c {
            '\\' | '^' | '_' | '{' | '}' => vec!['\\', c],
            c => vec![c],
        })
        .collect();
    // a sector run's m is imposed: said in every label of its points
    let imposed = match info.sectors {
        k if k >= 2 => format!(", m = {k}k imposed"),
        _ => String::new(),
    };
    let label = if show_name {
        format!(
            "τ = {tau:.1}, t/R = {:.0e}{imposed} ({name})",
            info.t_over_r
        )
    } else {
        format!("τ = {tau:.1}, t/R = {:.0e}{imposed}", info.t_over_r)
    };
    let w = Table::read(&run.join("wrinkles.csv"))?;
    let mut pts = vec![];
    let point = |figure: &str, label: String, x: f64, y: f64, look| SimPoint {
        figure: figure.into(),
        label,
        x,
        y,
        look: Some(look),
        in_legend: true,
    };
    let hoop_look = (look.0, Colour::GREY);
    // A step's sub-steps (bisection, halved increments) have rows of the same step number;
    // its profile file holds the last of them.
    let step_of = |i: usize| w.get(i, "step");
    let ends_step = |i: usize| i + 1 == w.rows.len() || step_of(i + 1) != step_of(i);
    // the mesh's imprint: the largest envelope of the inflated, unindented state; a state
    // past the onset whose envelope has not outgrown it twice has no wrinkled zone to draw
    let imprint = (0..w.rows.len())
        .find(|&i| w.get(i, "Delta") == Some(0.0))
        .and_then(|i| w.get(i, "amplitude (m)"))
        .unwrap_or(0.0);
    // the wrinkled rows: (row, Δ)
    let mut wrinkled: Vec<(usize, f64)> = vec![];
    let mut delta_max: f64 = 0.0;
    for i in 0..w.rows.len() {
        let Some(d) = w.get(i, "Delta") else { continue };
        delta_max = delta_max.max(d);
        if d <= 0.0 {
            continue;
        }
        if let Some(f) = w.get(i, "F") {
            pts.push(point("fig3", label.clone(), d, f, look));
        }
        let mut env = (w.get(i, "L_I envelope/l_p"), w.get(i, "L_O envelope/l_p"));
        if w.get(i, "amplitude (m)")
            .is_some_and(|a| a <= 2.0 * imprint)
        {
            env = (None, None);
        }
        let mut hoop = (w.get(i, "L_I hoop/l_p"), w.get(i, "L_O hoop/l_p"));
        if ends_step(i) {
            // the step's own profile, by the simulator's definitions of today (a run of an
            // older binary took the outermost crossing of the envelope's level, not the band,
            // and read the hoop stress of the pole's fan)
            if let Some((ze, zh)) = profile_zones(run, step_of(i))? {
                if let (Some(z), true) = (ze, env.0.is_some()) {
                    env = (Some(z.0 / info.l_p), Some(z.1 / info.l_p));
                }
                hoop = (zh.map(|z| z.0 / info.l_p), zh.map(|z| z.1 / info.l_p));
            }
        }
        if let (Some(li), Some(lo)) = env {
            let l = label.clone();
            pts.push(point("fig2", l.clone(), d, li, look));
            pts.push(point("fig2", l, d, lo, look));
            wrinkled.push((i, d));
        }
        if let (Some(li), Some(lo)) = hoop {
            if env.0.is_some() {
                let l = format!("{label}: σ_{{θθ}} < 0");
                for y in [li, lo] {
                    pts.push(SimPoint {
                        in_legend: false,
                        ..point("fig2", l.clone(), d, y, hoop_look)
                    });
                }
            }
        }
    }
    let Some(&(last, _)) = wrinkled.last() else {
        let onset = match shellindent_theory::stability::onset(tau) {
            Ok(o) if delta_max < o.delta_c => format!(
                ", below the onset Δ_c = {:.3} (m_c = {}) of the linear stability theory at its τ",
                o.delta_c, o.m_c
            ),
            Ok(o) => format!(
                ", past the onset Δ_c = {:.3} (m_c = {}) of the linear stability theory at its τ{}",
                o.delta_c,
                o.m_c,
                if info.tracked {
                    ": a mesh too coarse for m_c wrinkles, or an onset delayed by the cap's edge"
                } else {
                    ": stability tracking was off ([stability] track = false), so the onset was not sought"
                }
            ),
            Err(_) => String::new(),
        };
        eprintln!(
            "note: the run {} (τ = {tau:.1}) never wrinkled: axisymmetric up to Δ = {delta_max:.3}{onset}; its force points only",
            run.display()
        );
        return Ok(pts);
    };
    // fig. 4: the steps nearest the paper's depths, else the last wrinkled one
    let mut chosen: Vec<usize> = paper_sections
        .iter()
        .filter_map(|&target| {
            wrinkled
                .iter()
                .filter(|&&(i, _)| ends_step(i))
                .map(|&(i, d)| (i, (d / target - 1.0).abs()))
                .filter(|&(_, e)| e < 0.03)
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(i, _)| i)
        })
        .collect();
    chosen.dedup();
    if chosen.is_empty() {
        chosen.push(last);
    }
    // the paper's fig. 4 markers at its depths; another depth the series' shape in turn
    let paper_look = |d: f64| {
        [
            (6.1, MarkerShape::Circle, Colour::VERMILLION),
            (15.0, MarkerShape::Square, Colour::GREEN),
            (90.3, MarkerShape::Triangle, Colour::BLUE),
        ]
        .into_iter()
        .find(|&(t, _, _)| paper_sections.contains(&t) && (d / t - 1.0).abs() < 0.03)
        .map(|(_, shape, colour)| (shape, colour))
    };
    let others = [Colour::ORANGE, Colour::SKY, Colour::BLACK, Colour::PURPLE];
    for (k, &i) in chosen.iter().enumerate() {
        let step = w.get(i, "step").unwrap_or(0.0) as usize;
        let depth = w.get(i, "depth (m)").unwrap_or(0.0);
        let delta = w.get(i, "Delta").unwrap_or(0.0);
        let prof = Table::read(&run.join(format!("profile_{step:04}.csv")))?;
        let scale = (depth * info.radius).sqrt();
        // a depth the paper did not draw: the series' shape in a colour none of the paper's
        // depths uses (the series' own colour may be one of them: τ = 26.2's vermilion is
        // fig. 4's Δ = 6.1)
        let sec_look = paper_look(delta).unwrap_or((look.0, others[k % others.len()]));
        let sec = if show_name {
            format!("τ = {tau:.1}, Δ = {delta:.1}{imposed} ({name})")
        } else {
            format!("τ = {tau:.1}, Δ = {delta:.1}{imposed}")
        };
        let mut troughs = vec![];
        // about 45 markers a side over the axis (|x| ≤ 1.6), as the paper draws them
        let mut last_x = f64::NEG_INFINITY;
        for k in 0..prof.rows.len() {
            let (Some(r), Some(c), Some(t)) = (
                prof.get(k, "r (m)"),
                prof.get(k, "crest zeta/delta"),
                prof.get(k, "trough zeta/delta"),
            ) else {
                continue;
            };
            if r / scale - last_x < 0.035 && k + 1 < prof.rows.len() {
                continue;
            }
            last_x = r / scale;
            troughs.push(point("fig4", sec.clone(), -r / scale, t, sec_look));
            pts.push(point("fig4", sec.clone(), r / scale, c, sec_look));
        }
        pts.extend(troughs.into_iter().rev());
    }
    Ok(pts)
}
