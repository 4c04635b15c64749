//! The description of a plot: a [`Figure`] with its axes, data, annotations and an
//! optional [`Inset`], and the checks the file writers make before drawing it.

use anyhow::{bail, Result};

use crate::axes::{Axis, Scale};
use crate::series::{Marker, Series};
use crate::ticks;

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
    /// Outside the plot area, to its right, top-aligned (for a legend too long for any
    /// corner): the plot area narrows by the legend's width. An inset there goes top right.
    Right,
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

    /// The width a legend at [`Placement::Right`] takes off the page (its box and the gap
    /// beside it): add it to the width to keep the plot area's size. 0 without labelled
    /// series.
    pub fn legend_width(&self) -> f64 {
        let m = crate::layout::Metrics::new(crate::layout::positive_or(self.font_size, 18.0));
        crate::legend::legend_size(self, &m).map_or(0.0, |(w, _)| w + m.pad)
    }

    #[must_use]
    pub fn size(mut self, width: f64, height: f64) -> Self {
        self.width = width;
        self.height = height;
        self
    }

    /// Checks what [`crate::to_svg`] would otherwise repair or refuse silently: the sizes, the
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
