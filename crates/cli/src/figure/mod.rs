//! The figure writer: scientific line plots as SVG and PNG, and tables as CSV.
//!
//! A [`Figure`] describes a plot in data units: two [`Axis`] (linear or log10, each with a
//! label and a unit), a list of [`Series`] (lines or markers), point [`Marker`]s with a label,
//! an optional [`Inset`] (another figure drawn in a corner of the plot area) and a legend.
//! [`to_svg`] turns it into a self-contained SVG document; [`write_svg`] and [`write_png`]
//! write files atomically (through `shellindent_files`; tables go through its `write_csv`) (a temporary file in the same directory, then a
//! rename), so an error never leaves a half-written file under the requested name.
//!
//! ```ignore
//! use figure::{Axis, Figure, Inset, Marker, Series, Style};
//! let delta: Vec<f64> = (0..=40).map(|i| 10f64.powf(i as f64 / 10.0)).collect();
//! let fig = Figure::new("", Axis::log10("Δ = δR/l_p^2"), Axis::log10("F/(p l_p^2)"))
//!     .with_series(Series::line("F = 1.99 Δ", delta.iter().map(|&d| (d, 1.99 * d))))
//!     .with_series(Series::line("F = π Δ", delta.iter().map(|&d| (d, PI * d))).style(Style::Dashed))
//!     .with_marker(Marker::new((2.52, 5.0), "Δ_{c} ≈ 2.52"))
//!     .with_inset(Inset::new(other_figure));
//! figure::write_svg(&fig, "force.svg")?;
//! figure::write_png(&fig, "force.png")?; // 1200 × 900 pixels
//! figure::write_csv("force.csv", &["Delta (1)", "F (1)"], delta.iter().map(|&d| [d, 1.99 * d]))?;
//! ```
//!
//! The demonstration figure is written by
//! `cargo test -p shellindent --release -- --ignored figure_demo` (see `tests.rs`).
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

mod png;
mod svg;
mod text;
mod ticks;

#[cfg(test)]
mod tests;

use std::path::Path;

use anyhow::{bail, Result};

#[allow(unused_imports)]
pub use png::{png_size, render_png, write_png};
use shellindent_files::write_atomic;
pub use svg::to_svg;

/// How data values are placed along an axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Scale {
    /// Equal distances for equal differences.
    #[default]
    Linear,
    /// Equal distances for equal ratios; decade ticks labelled `10^k`.
    Log10,
}

/// One axis of a figure.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Axis {
    /// The quantity, with markup: `"Δ = δR/l_p^2"`.
    pub label: String,
    /// Its unit, drawn in parentheses after the label; empty for a dimensionless quantity.
    pub unit: String,
    /// Linear or log10.
    pub scale: Scale,
    /// The visible range `(low, high)` in data units; `None` for one fitted to the data
    /// (widened to whole ticks, or to whole decades on a log axis).
    pub range: Option<(f64, f64)>,
}

impl Axis {
    /// A linear axis with an automatic range.
    pub fn linear(label: impl Into<String>) -> Self {
        Axis {
            label: label.into(),
            ..Axis::default()
        }
    }

    /// A log10 axis with an automatic range.
    pub fn log10(label: impl Into<String>) -> Self {
        Axis {
            label: label.into(),
            scale: Scale::Log10,
            ..Axis::default()
        }
    }

    /// Sets the unit (`"nN"`, `"μm"`, `"N m^{-1}"`).
    #[must_use]
    pub fn unit(mut self, unit: impl Into<String>) -> Self {
        self.unit = unit.into();
        self
    }

    /// Fixes the visible range.
    #[must_use]
    pub fn range(mut self, low: f64, high: f64) -> Self {
        self.range = Some((low, high));
        self
    }
}

/// Shape of a point marker.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MarkerShape {
    Circle,
    Square,
    Triangle,
    Diamond,
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Style {
    /// A continuous line through the points.
    #[default]
    Solid,
    Dashed,
    Dotted,
    DashDot,
    /// An open marker at each point and no line (for measured or simulated data).
    Markers(MarkerShape),
}

/// An sRGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Colour {
    pub r: u8,
    pub g: u8,
    pub b: u8,
}

impl Colour {
    pub const BLACK: Colour = Colour::rgb(0, 0, 0);
    pub const GREY: Colour = Colour::rgb(0x77, 0x77, 0x77);
    pub const BLUE: Colour = Colour::rgb(0x00, 0x72, 0xB2);
    pub const VERMILLION: Colour = Colour::rgb(0xD5, 0x5E, 0x00);
    pub const GREEN: Colour = Colour::rgb(0x00, 0x9E, 0x73);
    pub const PURPLE: Colour = Colour::rgb(0xCC, 0x79, 0xA7);
    pub const ORANGE: Colour = Colour::rgb(0xE6, 0x9F, 0x00);
    pub const SKY: Colour = Colour::rgb(0x56, 0xB4, 0xE9);

    /// The palette, in the order given to series without a colour (Okabe & Ito 2008,
    /// distinguishable with the common colour-vision deficiencies).
    pub const PALETTE: [Colour; 7] = [
        Colour::BLUE,
        Colour::VERMILLION,
        Colour::GREEN,
        Colour::BLACK,
        Colour::PURPLE,
        Colour::ORANGE,
        Colour::SKY,
    ];

    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Colour { r, g, b }
    }

    /// The `i`-th colour of [`Colour::PALETTE`], cycling.
    pub fn palette(i: usize) -> Colour {
        Self::PALETTE[i % Self::PALETTE.len()]
    }

    /// `#rrggbb`.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.r, self.g, self.b)
    }
}

/// A set of points drawn one way, with an entry in the legend.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// The legend entry (markup allowed); empty for none.
    pub label: String,
    /// The points `(x, y)` in data units, drawn in this order.
    pub points: Vec<(f64, f64)>,
    pub style: Style,
    /// `None` for the next colour of the palette.
    pub colour: Option<Colour>,
}

impl Series {
    /// A solid line through `points`.
    pub fn line(label: impl Into<String>, points: impl IntoIterator<Item = (f64, f64)>) -> Self {
        Series {
            label: label.into(),
            points: points.into_iter().collect(),
            style: Style::Solid,
            colour: None,
        }
    }

    /// Markers of `shape` at `points`.
    pub fn markers(
        label: impl Into<String>,
        points: impl IntoIterator<Item = (f64, f64)>,
        shape: MarkerShape,
    ) -> Self {
        Series::line(label, points).style(Style::Markers(shape))
    }

    #[must_use]
    pub fn style(mut self, style: Style) -> Self {
        self.style = style;
        self
    }

    #[must_use]
    pub fn colour(mut self, colour: Colour) -> Self {
        self.colour = Some(colour);
        self
    }
}

/// A single marked point with a label next to it ("Δ_c ≈ 2.52").
#[derive(Clone, Debug, PartialEq)]
pub struct Marker {
    /// Where, in data units.
    pub at: (f64, f64),
    pub shape: MarkerShape,
    /// Filled (true) or open.
    pub filled: bool,
    pub colour: Colour,
    /// Drawn beside the point, on the side where it covers the least data; empty for none.
    pub label: String,
}

impl Marker {
    /// A filled black square at `at` with `label`.
    pub fn new(at: (f64, f64), label: impl Into<String>) -> Self {
        Marker {
            at,
            shape: MarkerShape::Square,
            filled: true,
            colour: Colour::BLACK,
            label: label.into(),
        }
    }

    #[must_use]
    pub fn shape(mut self, shape: MarkerShape, filled: bool) -> Self {
        self.shape = shape;
        self.filled = filled;
        self
    }

    #[must_use]
    pub fn colour(mut self, colour: Colour) -> Self {
        self.colour = colour;
        self
    }
}

/// Where a legend or an inset goes inside the plot area.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Placement {
    /// The corner where it covers the fewest drawn points (and nothing else placed).
    #[default]
    Auto,
    TopLeft,
    TopRight,
    BottomLeft,
    BottomRight,
}

/// A small figure drawn inside a corner of the plot area of another.
#[derive(Clone, Debug, PartialEq)]
pub struct Inset {
    /// What the inset shows; its own size, inset and PNG scale are ignored, its font is
    /// drawn at [`Inset::font_scale`] of the outer figure's.
    pub figure: Figure,
    pub placement: Placement,
    /// Width and height of the inset, labels included, as fractions of the plot area.
    pub width: f64,
    pub height: f64,
    /// Font size relative to the outer figure's.
    pub font_scale: f64,
}

impl Inset {
    /// An inset of 45 % × 45 % of the plot area, placed automatically, at 80 % font size.
    pub fn new(figure: Figure) -> Self {
        Inset {
            figure,
            placement: Placement::Auto,
            width: 0.45,
            height: 0.45,
            font_scale: 0.8,
        }
    }

    #[must_use]
    pub fn placement(mut self, placement: Placement) -> Self {
        self.placement = placement;
        self
    }

    #[must_use]
    pub fn size(mut self, width: f64, height: f64) -> Self {
        self.width = width;
        self.height = height;
        self
    }
}

/// A plot: axes, data, annotations and layout options. See the module documentation.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Drawn above the plot; empty for none (journals usually put it in the caption).
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    pub series: Vec<Series>,
    pub markers: Vec<Marker>,
    pub inset: Option<Box<Inset>>,
    /// `None` hides the legend; it is also left out when no series has a label.
    pub legend: Option<Placement>,
    /// Size in SVG user units (CSS pixels).
    pub width: f64,
    pub height: f64,
    /// Size of axis labels in user units; tick labels and legend are 85 % of it.
    pub font_size: f64,
    /// PNG pixels per SVG unit.
    pub png_scale: f64,
}

impl Figure {
    /// An empty 600 × 450 figure with 18-unit labels, PNG at 2 pixels per unit.
    pub fn new(title: impl Into<String>, x: Axis, y: Axis) -> Self {
        Figure {
            title: title.into(),
            x,
            y,
            series: Vec::new(),
            markers: Vec::new(),
            inset: None,
            legend: Some(Placement::Auto),
            width: 600.0,
            height: 450.0,
            font_size: 18.0,
            png_scale: 2.0,
        }
    }

    #[must_use]
    pub fn with_series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    #[must_use]
    pub fn with_marker(mut self, marker: Marker) -> Self {
        self.markers.push(marker);
        self
    }

    #[must_use]
    pub fn with_inset(mut self, inset: Inset) -> Self {
        self.inset = Some(Box::new(inset));
        self
    }

    /// `None` hides the legend.
    #[must_use]
    pub fn legend(mut self, placement: Option<Placement>) -> Self {
        self.legend = placement;
        self
    }

    #[must_use]
    pub fn size(mut self, width: f64, height: f64) -> Self {
        self.width = width;
        self.height = height;
        self
    }

    /// Checks what [`to_svg`] would otherwise repair or refuse silently: the sizes, the
    /// axis ranges (of the inset too) and the PNG scale. The error names the bad value and
    /// what is accepted.
    pub fn check(&self) -> Result<()> {
        self.check_inner("figure")
    }

    fn check_inner(&self, what: &str) -> Result<()> {
        for (name, v) in [
            ("width", self.width),
            ("height", self.height),
            ("font_size", self.font_size),
        ] {
            if !(v.is_finite() && v > 0.0 && v <= 100_000.0) {
                bail!("{what} {name} = {v} must be a finite number in (0, 100000]");
            }
        }
        if !(self.png_scale.is_finite() && self.png_scale > 0.0) {
            bail!(
                "{what} png_scale = {} must be a finite number > 0",
                self.png_scale
            );
        }
        for (name, axis) in [("x", &self.x), ("y", &self.y)] {
            if let Some((lo, hi)) = axis.range {
                if !ticks::usable_range(axis.scale, lo, hi) {
                    let need = match axis.scale {
                        Scale::Linear => "finite with low < high",
                        Scale::Log10 => "finite with 0 < low < high",
                    };
                    bail!("{what} {name} axis range ({lo}, {hi}) is not usable: it must be {need}");
                }
            }
        }
        if let Some(inset) = &self.inset {
            for (name, v) in [
                ("width", inset.width),
                ("height", inset.height),
                ("font_scale", inset.font_scale),
            ] {
                if !(v.is_finite() && v > 0.0 && v <= 1.0) {
                    bail!("{what} inset {name} = {v} must be a fraction in (0, 1]");
                }
            }
            inset.figure.check_inner("inset")?;
        }
        Ok(())
    }
}

/// Writes `figure` as an SVG document to `path` (atomically, see
/// [`shellindent_files::write_atomic`]).
pub fn write_svg(figure: &Figure, path: impl AsRef<Path>) -> Result<()> {
    let path = path.as_ref();
    figure
        .check()
        .map_err(|e| e.context(format!("cannot draw {}", path.display())))?;
    Ok(write_atomic(path, to_svg(figure).as_bytes())?)
}

/// Escapes `&`, `<`, `>`, `"` and `'` for XML text and attribute values, and drops the
/// characters that XML 1.0 does not allow.
pub(crate) fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' | '\n' | '\r' => out.push(' '),
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => {}
            c => out.push(c),
        }
    }
    out
}

/// A coordinate for the SVG: at most two decimals, no `-0`, and never `NaN` or `inf`
/// (non-finite input, which the drawing code does not produce, gives 0).
pub(crate) fn svg_number(v: f64) -> String {
    if !v.is_finite() {
        return "0".to_owned();
    }
    let v = v.clamp(-1e7, 1e7);
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" || s.is_empty() {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}
