//! The simulation points overlaid on the figures: read from the `--sim` CSV.

use anyhow::{bail, Context, Result};
use shellindent_figure::{Colour, Figure, MarkerShape, Placement, Series};
use std::path::Path;

/// The marker shape and colour of a simulation series.
pub type Look = (MarkerShape, Colour);

/// A simulation point from `--sim`.
pub struct SimPoint {
    /// `fig2`, `fig3` or `fig4`.
    pub figure: String,
    /// The legend entry ("τ = 52.5").
    pub label: String,
    /// In the figure's units.
    pub x: f64,
    pub y: f64,
    /// The marker and colour of its series (the first point of a label decides); None:
    /// the next shape in turn and the palette's next colour.
    pub look: Option<Look>,
    /// Whether its series has a legend entry (the grey hoop-stress points of `--sim DIR`
    /// are explained in the axis label instead, to keep the legend short).
    pub in_legend: bool,
}

/// Reads the `--sim` CSV: the header `figure,label,x,y`, then one point a line.
pub fn read_sim(path: &Path) -> Result<Vec<SimPoint>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read the simulation file {}", path.display()))?;
    let mut lines = text.lines();
    let header = lines.next().unwrap_or("").trim();
    if header != "figure,label,x,y" {
        bail!(
            "{}: the first line must be the header figure,label,x,y (found {header:?})",
            path.display()
        );
    }
    let mut out = vec![];
    for (i, line) in lines.enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        let parse = |s: &str| s.parse::<f64>().ok().filter(|v| v.is_finite());
        match (f.len(), f.get(2).and_then(|s| parse(s)), f.get(3).and_then(|s| parse(s))) {
            (4, Some(x), Some(y)) if ["fig2", "fig3", "fig4"].contains(&f[0]) => out.push(SimPoint {
                figure: f[0].to_string(),
                label: f[1].to_string(),
                x,
                y,
                look: None,
                in_legend: true,
            }),
            _ => bail!(
                "{} line {}: expected figure (fig2|fig3|fig4),label,x,y with finite numbers, found {line:?}",
                path.display(),
                i + 2
            ),
        }
    }
    Ok(out)
}

/// Add the simulation series of one figure, one series per label (its look from its first
/// point, else one marker shape per label in turn).
pub fn with_sim(mut fig: Figure, sim: &[SimPoint], figure: &str) -> Figure {
    let mut labels: Vec<(&str, Option<Look>, bool)> = vec![];
    for p in sim.iter().filter(|p| p.figure == figure) {
        if !labels.iter().any(|(l, _, _)| *l == p.label) {
            labels.push((&p.label, p.look, p.in_legend));
        }
    }
    let shapes = [
        MarkerShape::Triangle,
        MarkerShape::Square,
        MarkerShape::Circle,
        MarkerShape::Diamond,
    ];
    for (i, (l, look, in_legend)) in labels.iter().enumerate() {
        let pts: Vec<(f64, f64)> = sim
            .iter()
            .filter(|p| p.figure == figure && p.label == *l)
            .map(|p| (p.x, p.y))
            .collect();
        let name = if *in_legend {
            format!("simulation {l}")
        } else {
            String::new()
        };
        let series = match look {
            Some((shape, colour)) => Series::markers(name, pts, *shape).colour(*colour),
            None => Series::markers(name, pts, shapes[i % 4]),
        };
        fig = fig.with_series(series);
    }
    if labels.is_empty() {
        return fig;
    }
    // the simulated series make the legend too long for a corner of the plot (it covered
    // the simulated F of fig. 3 and the sections of fig. 4): beside it, the page widened
    // so that the plot keeps its size
    let fig = fig.legend(Some(Placement::Right));
    let (w, h) = (fig.width + fig.legend_width(), fig.height);
    fig.size(w, h)
}

/// All the simulation points in the format `read_sim` reads (`figure,label,x,y`).
pub fn write_sim(path: &Path, sim: &[SimPoint]) -> Result<()> {
    let mut text = String::from("figure,label,x,y\n");
    for p in sim {
        let label = p.label.replace(',', ";");
        text.push_str(&format!("{},{label},{:e},{:e}\n", p.figure, p.x, p.y));
    }
    shellindent_files::write_atomic(path, text.as_bytes())
        .with_context(|| format!("cannot write {}", path.display()))
}
