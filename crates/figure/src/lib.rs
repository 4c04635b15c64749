//! The figure writer: scientific line plots as SVG and PNG. It knows no physics.
//!
//! A [`Figure`] describes a plot in data units: two [`Axis`] (linear or log10, each with a
//! label and a unit), a list of [`Series`] (lines or markers), point [`Marker`]s with a label,
//! an optional [`Inset`] (another figure drawn in a corner of the plot area) and a legend.
//! [`to_svg`] turns it into a self-contained SVG document; [`write_svg`] and [`write_png`]
//! write files atomically (through `shellindent_files`; tables go through its `write_csv`) (a temporary file in the same directory, then a
//! rename), so an error never leaves a half-written file under the requested name.
//!
//! ```ignore
//! use shellindent_figure::{Axis, Figure, Inset, Marker, Series, Style};
//! let delta: Vec<f64> = (0..=40).map(|i| 10f64.powf(i as f64 / 10.0)).collect();
//! let fig = Figure::new("", Axis::log10("Δ = δR/l_p^2"), Axis::log10("F/(p l_p^2)"))
//!     .with_series(Series::line("F = 1.99 Δ", delta.iter().map(|&d| (d, 1.99 * d))))
//!     .with_series(Series::line("F = π Δ", delta.iter().map(|&d| (d, PI * d))).style(Style::Dashed))
//!     .with_marker(Marker::new((2.52, 5.0), "Δ_{c} ≈ 2.52"))
//!     .with_inset(Inset::new(other_figure));
//! shellindent_figure::write_svg(&fig, "force.svg")?;
//! shellindent_figure::write_png(&fig, "force.png")?; // 1200 × 900 pixels
//! shellindent_files::write_csv("force.csv", &["Delta (1)", "F (1)"], delta.iter().map(|&d| [d, 1.99 * d]))?;
//! ```
//!
//! The demonstration figure is written by
//! `cargo test -p shellindent-figure --release -- --ignored figure_demo` (see
//! `tests/figure.rs`).
//!
//! # Conventions
//!
//! * Points that are not finite, and points with a coordinate <= 0 on a log axis, are
//!   skipped; a line is broken at a skipped point (as matplotlib does for NaN). Nothing
//!   here panics on data, and no `NaN` or `inf` reaches the SVG.
//! * A user range that cannot be drawn (not finite, empty, or not positive on a log axis)
//!   is replaced by the automatic one in [`to_svg`]; the file writers refuse it instead,
//!   with an error naming the axis and the range ([`Figure::check`]).
//! * Sizes are in SVG user units (CSS pixels): a figure is [`Figure::width`] ×
//!   [`Figure::height`] units, and its PNG has [`Figure::png_scale`] pixels per unit.
//! * Text is drawn as outlines of the embedded DejaVu Sans (see `text`): the SVG holds no
//!   `<text>` and needs no font, and rasterizing it never consults the system's fonts.
//!   Labels accept `^{..}` / `_{..}` for superscripts and subscripts.
//! * Style: a closed frame with inward major and minor ticks on all four sides, no grid,
//!   a colour-blind-safe palette (Okabe & Ito) for series without a colour of their own.
//!
//! # Modules, by concern
//!
//! * `figure`: the description of a plot ([`Figure`], [`Inset`], [`Placement`]) and its
//!   checks; `axes`: the axes ([`Axis`], [`Scale`]), their frame, ticks and labels, with
//!   the tick positions and labels computed in `ticks`; `series`: the data ([`Series`],
//!   [`Marker`], [`Style`], [`Colour`]) and how lines and markers are drawn and clipped;
//!   `legend`: the legend and the labels of marked points.
//! * `layout`: rectangles, sizes from the font size, the margins around the plot area and
//!   the placement of things inside it; `svg`: the SVG document; `text`: text as glyph
//!   outlines; `raster`: the PNG.

mod axes;
mod figure;
mod layout;
mod legend;
mod raster;
mod series;
mod svg;
mod text;
mod ticks;

use std::path::Path;

use anyhow::Result;
use shellindent_files::write_atomic;

pub use axes::{Axis, Scale};
pub use figure::{Figure, Inset, Placement};
pub use raster::{png_size, render_png, write_png};
pub use series::{Colour, Marker, MarkerShape, Series, Style};
pub use svg::to_svg;

/// Writes `figure` as an SVG document to `path` (atomically, see
/// [`shellindent_files::write_atomic`]).
pub fn write_svg(figure: &Figure, path: impl AsRef<Path>) -> Result<()> {
    let path = path.as_ref();
    figure
        .check()
        .map_err(|e| e.context(format!("cannot draw {}", path.display())))?;
    Ok(write_atomic(path, to_svg(figure).as_bytes())?)
}
