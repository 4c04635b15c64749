//! `shellindent paper`: the paper's figures 2–4 and its table of constants, from the
//! theory models. One module per figure (`fig2`, `fig3`, `fig4`, and our own `neutral`,
//! with `--stability`) and for the `table`; the
//! simulation points overlaid on the figures come from `overlay` (the hook for `--sim`).

mod fig2;
mod fig3;
mod fig4;
mod neutral;
pub mod overlay;
mod table;

use crate::output::Progress;
use anyhow::Result;
use clap::Args;
use shellindent_figure::{write_png, write_svg, Figure, Series};
use shellindent_files::write_csv;
use shellindent_theory::asymptotics::Constants;
use shellindent_theory::membrane::{MembraneShell, MembraneSolution};
use shellindent_theory::onset::Onset;
use shellindent_theory::tension_field::{TensionField, TensionFieldSolution};
use shellindent_theory::Model;
use std::path::{Path, PathBuf};

/// Reproduce the paper's figures 2, 3 and 4 (SVG, PNG and the CSV of every curve) and its
/// table of constants (Markdown and JSON) from the theory.
///
/// fig2: L_I/ℓ_p and L_O/ℓ_p against Δ = δR/ℓ_p²; fig3: F/(pℓ_p²) against Δ with the stiffness
/// k = F/(pRδ) in an inset; fig4: cross-sections ζ/δ against r/(δR)^{1/2} at Δ = 6.1, 15 and
/// 90.3. Simulation points, where the paper shows them, come from --sim.
#[derive(Args, Debug)]
pub struct PaperArgs {
    /// Output folder (created if missing).
    #[arg(long, default_value = "out/paper")]
    pub out: PathBuf,
    /// Simulation points to overlay: a CSV with the header `figure,label,x,y`, where figure
    /// is fig2, fig3 or fig4 and x, y are in the figure's units; or a run folder of
    /// `shellindent simulate` (it holds wrinkles.csv), or a folder whose sub-folders are run
    /// folders (one level down, e.g. runs/tau26, runs/tau52, runs/tau177, runs/tau378 from
    /// examples/paper_tau*.toml). Each run is known by the τ and t/R of its configuration;
    /// the paper's four series (τ = 26.2, 52.5 at t/R = 3e-4, 177 at 2e-3, 378 at 1e-3) get
    /// the paper's markers, and a note names each of them that has no run. Drawn: L_I, L_O
    /// (the band of envelope A ≥ 0.1 max A about its maximum, coloured; σ̄_θθ < 0, grey) at every wrinkled step (fig2), F
    /// at every step (fig3), and the trough (r < 0) and crest (r > 0) sections ζ/δ at the
    /// steps nearest the paper's Δ = 6.1, 15 (τ = 52.5) and 90.3 (τ = 26.2), else at a run's
    /// last wrinkled step (fig4). A run that never wrinkled gives its F points and a note;
    /// a run without summary.json (still going, or interrupted) is drawn from
    /// checkpoint.json as far as it got. All simulated points also go to sim_points.csv.
    #[arg(long, value_name = "FILE|DIR")]
    pub sim: Option<PathBuf>,
    /// Also draw our figure of the neutral curves Δ_n(m) of the linear stability with bending
    /// at τ = 26.2, 52.5, 177, 378 (neutral.svg/png/csv; not in the paper; a few CPU seconds
    /// more, minutes on a loaded machine).
    #[arg(long)]
    pub stability: bool,
    #[command(flatten)]
    pub accuracy: crate::commands::ToleranceArgs,
}

fn slug(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect::<String>()
        .split('-')
        .filter(|p| !p.is_empty())
        .collect::<Vec<_>>()
        .join("-")
}

/// Write a figure as SVG and PNG, and each of its curves as CSV.
fn write_figure(dir: &Path, name: &str, fig: &Figure, xh: &str, yh: &str) -> Result<Vec<PathBuf>> {
    fig.check()?;
    let mut written = vec![];
    let svg = dir.join(format!("{name}.svg"));
    write_svg(fig, &svg)?;
    let png = dir.join(format!("{name}.png"));
    write_png(fig, &png)?;
    written.push(svg);
    written.push(png);
    let mut all: Vec<&Series> = fig.series.iter().collect();
    if let Some(inset) = &fig.inset {
        all.extend(inset.figure.series.iter());
    }
    // a series without a legend entry is written with the others in sim_points.csv
    for s in all.into_iter().filter(|s| !s.label.is_empty()) {
        let path = dir.join(format!("{name}_{}.csv", slug(&s.label)));
        let rows: Vec<[f64; 2]> = s
            .points
            .iter()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|&(x, y)| [x, y])
            .collect();
        write_csv(&path, &[xh, yh], rows)?;
        written.push(path);
    }
    Ok(written)
}

/// What the figures and the table are drawn from.
pub struct Theory {
    /// The constants of the large-indentation limit.
    pub consts: Constants,
    /// The onset of wrinkling of the membrane shell.
    pub onset: Onset,
    /// The axisymmetric membrane shell at 61 depths 0.1 <= Δ <= 50, geometrically spaced.
    pub axi: Vec<MembraneSolution>,
    /// The tension-field model, and its solutions at 90 depths from just above the onset
    /// to Δ = 1000.
    pub ft_model: TensionField,
    pub ft: Vec<TensionFieldSolution>,
}

/// The simulation points to overlay: today those of the `--sim` CSV.
fn simulation_points(a: &PaperArgs) -> Result<Vec<overlay::SimPoint>> {
    match &a.sim {
        Some(p) if p.is_dir() => super::paper_sim::points(p),
        Some(p) => overlay::read_sim(p),
        None => Ok(vec![]),
    }
}

pub fn run(a: PaperArgs) -> Result<()> {
    // Check everything we can before any work.
    let sim = simulation_points(&a)?;
    let tol = a.accuracy.tol()?;
    crate::output::prepare_folder(&a.out)?;

    let progress = Progress::new("paper", 6);
    let consts = Constants::compute();
    let membrane = MembraneShell {
        tol,
        ..MembraneShell::default()
    };
    let onset = membrane.onset(1e-10)?;
    progress.tick(1);
    // The axisymmetric membrane shell: F and the compressive annulus.
    let axi_deltas: Vec<f64> = (0..61)
        .map(|i| 0.1 * (500.0f64).powf(i as f64 / 60.0))
        .collect();
    let axi: Vec<MembraneSolution> = membrane
        .sweep(&axi_deltas)
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?;
    progress.tick(2);
    // The tension field from just above the onset to Δ = 1000.
    let dc = onset.delta_c;
    let ft_deltas: Vec<f64> = (0..90)
        .map(|i| dc + 2e-3 * ((1000.0 - dc) / 2e-3f64).powf(i as f64 / 89.0))
        .collect();
    let ft_model = TensionField {
        tol,
        ..TensionField::default()
    };
    let ft: Vec<TensionFieldSolution> = ft_model
        .sweep(&ft_deltas)
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?;
    progress.tick(3);
    let theory = Theory {
        consts,
        onset,
        axi,
        ft_model,
        ft,
    };
    let mut written = vec![];
    let fig2 = fig2::figure(&theory, &sim);
    written.extend(write_figure(
        &a.out,
        "fig2",
        &fig2,
        "delta (dR/l_p^2)",
        "L (l_p)",
    )?);
    progress.tick(4);
    let fig3 = fig3::figure(&theory, &sim);
    written.extend(write_figure(
        &a.out,
        "fig3",
        &fig3,
        "delta (dR/l_p^2)",
        "F (p l_p^2)",
    )?);
    progress.tick(5);
    let fig4 = fig4::figure(&theory, &sim)?;
    written.extend(write_figure(
        &a.out,
        "fig4",
        &fig4,
        "r/(dR)^(1/2)",
        "zeta/delta",
    )?);
    written.extend(table::write(&theory, &a.out)?);
    if !sim.is_empty() {
        let path = a.out.join("sim_points.csv");
        overlay::write_sim(&path, &sim)?;
        written.push(path);
    }
    progress.tick(6);
    if a.stability {
        let curves = neutral::curves()?;
        written.extend(write_figure(
            &a.out,
            "neutral",
            &neutral::figure(&curves),
            "m",
            "delta_n (dR/l_p^2)",
        )?);
    }
    for w in &written {
        crate::output::line(w.display())?;
    }
    Ok(())
}
