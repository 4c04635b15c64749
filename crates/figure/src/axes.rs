//! The axes: their description ([`Axis`], [`Scale`]), the map from data to the page, the
//! frame with its ticks and tick labels, and the axis labels and title around it. Tick
//! positions and labels are computed in [`crate::ticks`].

use std::fmt::Write as _;

use crate::layout::{Metrics, Rect};
use crate::svg::{svg_number as num, Canvas};
use crate::text::{self, Anchor, Paint};
use crate::ticks::{self, Ticks};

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

/// Maps data to the frame along one axis.
#[derive(Clone, Copy)]
pub(crate) struct AxisMap {
    scale: Scale,
    /// Transformed range ends (values, or log10 of values).
    t0: f64,
    t1: f64,
    /// Page coordinates of the range ends.
    p0: f64,
    p1: f64,
}

impl AxisMap {
    pub(crate) fn new(scale: Scale, (lo, hi): (f64, f64), p0: f64, p1: f64) -> Self {
        AxisMap {
            scale,
            t0: ticks::transform(scale, lo),
            t1: ticks::transform(scale, hi),
            p0,
            p1,
        }
    }

    /// The page coordinate of `v`, or `None` where it cannot be drawn.
    pub(crate) fn map(&self, v: f64) -> Option<f64> {
        if !v.is_finite() || (self.scale == Scale::Log10 && v <= 0.0) {
            return None;
        }
        let t = (ticks::transform(self.scale, v) - self.t0) / (self.t1 - self.t0);
        let p = self.p0 + t * (self.p1 - self.p0);
        p.is_finite().then_some(p)
    }
}

/// Whether a point can be placed on both axes.
pub(crate) fn drawable(x: &Axis, y: &Axis, (px, py): (f64, f64)) -> bool {
    let ok = |a: &Axis, v: f64| v.is_finite() && (a.scale == Scale::Linear || v > 0.0);
    ok(x, px) && ok(y, py)
}

/// The axis label with its unit and the power of ten taken out of the tick labels.
pub(crate) fn axis_title(axis: &Axis, factor: Option<i32>) -> String {
    let power = factor.map(|e| format!("10^{{{}}}", ticks::format_fixed(f64::from(e), 0)));
    let paren = match (power, axis.unit.is_empty()) {
        (Some(p), false) => format!("{p} {}", axis.unit),
        (Some(p), true) => format!("×{p}"),
        (None, false) => axis.unit.clone(),
        (None, true) => String::new(),
    };
    match (axis.label.is_empty(), paren.is_empty()) {
        (_, true) => axis.label.clone(),
        (true, false) => format!("({paren})"),
        (false, false) => format!("{} ({paren})", axis.label),
    }
}

/// Which labelled ticks to label so that neighbouring labels do not collide: every
/// `stride`-th, for the smallest stride that leaves `gap` between extents.
fn label_stride(positions: &[(f64, f64)], gap: f64) -> usize {
    // positions: (centre, extent along the axis)
    for stride in 1..=positions.len().max(1) {
        let kept: Vec<&(f64, f64)> = positions.iter().step_by(stride).collect();
        let fits = kept.windows(2).all(|w| {
            let (c0, e0) = *w[0];
            let (c1, e1) = *w[1];
            (c1 - c0).abs() >= (e0 + e1) / 2.0 + gap
        });
        if fits {
            return stride;
        }
    }
    positions.len().max(1)
}

/// Draws the frame, the major and minor ticks on its four sides (pointing in) and the tick
/// labels, left and below, thinned where they would collide.
pub(crate) fn draw_frame_and_ticks(
    canvas: &mut Canvas,
    frame: &Rect,
    (xm, ym): (&AxisMap, &AxisMap),
    (xt, yt): (&Ticks, &Ticks),
    m: &Metrics,
) {
    let major = 0.42 * m.tick;
    let minor = 0.24 * m.tick;
    let mut d = String::new();
    let eps = 0.01;
    let in_x = |p: f64| p >= frame.x - eps && p <= frame.right() + eps;
    let in_y = |p: f64| p >= frame.y - eps && p <= frame.bottom() + eps;
    let xticks = xt
        .major
        .iter()
        .map(|t| (t.value, major))
        .chain(xt.minor.iter().map(|&v| (v, minor)));
    for (v, len) in xticks {
        if let Some(p) = xm.map(v).filter(|&p| in_x(p)) {
            let _ = write!(
                d,
                "M{x} {}v-{l}M{x} {}v{l}",
                num(frame.bottom()),
                num(frame.y),
                x = num(p),
                l = num(len)
            );
        }
    }
    let yticks = yt
        .major
        .iter()
        .map(|t| (t.value, major))
        .chain(yt.minor.iter().map(|&v| (v, minor)));
    for (v, len) in yticks {
        if let Some(p) = ym.map(v).filter(|&p| in_y(p)) {
            let _ = write!(
                d,
                "M{} {y}h{l}M{} {y}h-{l}",
                num(frame.x),
                num(frame.right()),
                y = num(p),
                l = num(len)
            );
        }
    }
    let _ = writeln!(
        canvas.body,
        "<path d=\"{d}\" fill=\"none\" stroke=\"#000000\" stroke-width=\"{}\"/>",
        num(0.9 * m.u)
    );
    let _ = writeln!(
        canvas.body,
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#000000\" stroke-width=\"{}\"/>",
        num(frame.x),
        num(frame.y),
        num(frame.w),
        num(frame.h),
        num(1.0 * m.u)
    );

    // Tick labels, thinned where they would collide.
    let gap = m.gap;
    let paint = Paint::default();
    let xl: Vec<(f64, &str)> = xt
        .major
        .iter()
        .filter(|t| !t.label.is_empty())
        .filter_map(|t| {
            xm.map(t.value)
                .filter(|&p| in_x(p))
                .map(|p| (p, t.label.as_str()))
        })
        .collect();
    let extents: Vec<(f64, f64)> = xl
        .iter()
        .map(|(p, l)| (*p, text::width(l, m.tick)))
        .collect();
    let stride = label_stride(&extents, 0.6 * m.tick);
    let baseline = frame.bottom() + gap + m.cap * m.tick + 0.12 * m.tick;
    for (p, l) in xl.iter().step_by(stride) {
        canvas.text(l, m.tick, *p, baseline, Anchor::Middle, &paint);
    }
    let yl: Vec<(f64, &str)> = yt
        .major
        .iter()
        .filter(|t| !t.label.is_empty())
        .filter_map(|t| {
            ym.map(t.value)
                .filter(|&p| in_y(p))
                .map(|p| (p, t.label.as_str()))
        })
        .collect();
    let extents: Vec<(f64, f64)> = yl.iter().map(|(p, _)| (*p, 1.1 * m.tick)).collect();
    let stride = label_stride(&extents, 0.3 * m.tick);
    for (p, l) in yl.iter().step_by(stride) {
        canvas.text(
            l,
            m.tick,
            frame.x - gap,
            p + 0.5 * m.cap * m.tick,
            Anchor::End,
            &paint,
        );
    }
}

/// Draws the axis labels (below the frame, and rotated left of it) and the title above it.
pub(crate) fn draw_axis_labels(
    canvas: &mut Canvas,
    outer: &Rect,
    frame: &Rect,
    m: &Metrics,
    (xlabel, ylabel): (&str, &str),
    title: &str,
) {
    let (pad, gap) = (m.pad, m.gap);
    let axis_paint = Paint::default();
    if !xlabel.is_empty() {
        let baseline = frame.bottom() + gap + m.tick + 0.4 * m.label + 0.78 * m.label;
        canvas.text(
            xlabel,
            m.label,
            frame.x + frame.w / 2.0,
            baseline,
            Anchor::Middle,
            &axis_paint,
        );
    }
    if !ylabel.is_empty() {
        let baseline = outer.x + pad + 0.82 * m.label;
        let paint = Paint {
            rotate: -90.0,
            ..Paint::default()
        };
        canvas.text(
            ylabel,
            m.label,
            baseline,
            frame.y + frame.h / 2.0,
            Anchor::Middle,
            &paint,
        );
    }
    if !title.is_empty() {
        let baseline = outer.y + pad + 0.8 * m.title;
        canvas.text(
            title,
            m.title,
            frame.x + frame.w / 2.0,
            baseline,
            Anchor::Middle,
            &axis_paint,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_titles_carry_units_and_factors() {
        let a = Axis::linear("δ").unit("m");
        assert_eq!(axis_title(&a, None), "δ (m)");
        assert_eq!(axis_title(&a, Some(-6)), "δ (10^{\u{2212}6} m)");
        assert_eq!(axis_title(&Axis::linear("F"), Some(3)), "F (×10^{3})");
        assert_eq!(axis_title(&Axis::linear("Δ"), None), "Δ");
    }
}
