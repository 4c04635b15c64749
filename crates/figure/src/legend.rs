//! Things written over the data inside the frame: the legend, and the labels of marked
//! points, each put where it covers the least data and nothing placed before it.

use std::fmt::Write as _;

use crate::layout::{coverage, place, Metrics, Rect};
use crate::series::{dash_attr, marker_path, marker_radius};
use crate::svg::{svg_number as num, Canvas};
use crate::text::{self, Anchor, Paint};
use crate::{Colour, Figure, Placement, Series, Style};

/// Draws the label of a marked point beside it and returns the rectangle it covers.
pub(crate) fn draw_marker_label(
    canvas: &mut Canvas,
    (x, y): (f64, f64),
    label: &str,
    r: f64,
    m: &Metrics,
    frame: &Rect,
    (samples, taken): (&[(f64, f64)], &[Rect]),
) -> Rect {
    let size = m.legend;
    let w = text::width(label, size);
    let h = 1.05 * size; // cap height plus room for scripts
    let d = r + 0.3 * size;
    // (anchor x offset, baseline offset, anchor) for E, NE, SE, W, NW, SW, N, S.
    let cands: [(f64, f64, Anchor); 8] = [
        (d, 0.5 * m.cap * size, Anchor::Start),
        (0.6 * d, -0.6 * d, Anchor::Start),
        (0.6 * d, 0.6 * d + m.cap * size, Anchor::Start),
        (-d, 0.5 * m.cap * size, Anchor::End),
        (-0.6 * d, -0.6 * d, Anchor::End),
        (-0.6 * d, 0.6 * d + m.cap * size, Anchor::End),
        (0.0, -d - 0.1 * size, Anchor::Middle),
        (0.0, d + m.cap * size, Anchor::Middle),
    ];
    let rect_of = |(dx, dy, a): (f64, f64, Anchor)| {
        let x0 = match a {
            Anchor::Start => x + dx,
            Anchor::Middle => x + dx - w / 2.0,
            Anchor::End => x + dx - w,
        };
        // From a bit above cap height to a bit below the baseline.
        Rect {
            x: x0,
            y: y + dy - 0.88 * h,
            w,
            h,
        }
    };
    let score = |r: &Rect| {
        let outside = if r.inside(frame) { 0 } else { 10_000 };
        coverage(&r.grow(0.25 * size), samples)
            + outside
            + 100_000 * taken.iter().filter(|t| t.overlaps(r)).count()
    };
    let best = cands
        .iter()
        .enumerate()
        .min_by_key(|(i, c)| (score(&rect_of(**c)), *i))
        .map(|(_, c)| *c)
        .unwrap_or(cands[0]);
    let paint = Paint {
        halo: 0.25 * size,
        ..Paint::default()
    };
    canvas.text(label, size, x + best.0, y + best.1, best.2, &paint);
    rect_of(best)
}

/// The labelled series of `fig`, with their palette index.
fn entries(fig: &Figure) -> Vec<(usize, &Series)> {
    fig.series
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.label.is_empty())
        .collect()
}

/// Width and height of the legend box of `fig` (None: no labelled series).
pub(crate) fn legend_size(fig: &Figure, m: &Metrics) -> Option<(f64, f64)> {
    let entries = entries(fig);
    if entries.is_empty() {
        return None;
    }
    let size = m.legend;
    let label_w = entries
        .iter()
        .map(|(_, s)| text::width(&s.label, size))
        .fold(0.0, f64::max);
    let (inner, sample) = (0.5 * size, 2.2 * size);
    Some((
        inner + sample + 0.5 * size + label_w + inner,
        entries.len() as f64 * 1.4 * size + 2.0 * 0.3 * size,
    ))
}

/// Draws the legend of the labelled series of `fig` in a box at `placement`: a corner of
/// the `frame`, or for [`Placement::Right`] beside it, at the right edge of `outer`.
pub(crate) fn draw_legend(
    canvas: &mut Canvas,
    fig: &Figure,
    placement: Placement,
    (frame, outer): (&Rect, &Rect),
    (m, margin): (&Metrics, f64),
    (samples, taken): (&[(f64, f64)], &[Rect]),
) {
    let Some((w, h)) = legend_size(fig, m) else {
        return;
    };
    let entries = entries(fig);
    let size = m.legend;
    let row = 1.4 * size;
    let sample = 2.2 * size;
    let inner = 0.5 * size;
    let order = [
        Placement::TopLeft,
        Placement::TopRight,
        Placement::BottomRight,
        Placement::BottomLeft,
    ];
    let r = if placement == Placement::Right {
        Rect {
            x: outer.right() - m.pad - w,
            y: frame.y,
            w,
            h,
        }
    } else {
        place(placement, &order, frame, (w, h), margin, samples, taken)
    };
    let _ = writeln!(
        canvas.body,
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" rx=\"{}\" fill=\"#ffffff\" fill-opacity=\"0.9\" \
         stroke=\"#a0a0a0\" stroke-width=\"{}\"/>",
        num(r.x),
        num(r.y),
        num(r.w),
        num(r.h),
        num(2.0 * m.u),
        num(0.7 * m.u)
    );
    let paint = Paint::default();
    for (row_i, (i, s)) in entries.iter().enumerate() {
        let yc = r.y + 0.3 * size + (row_i as f64 + 0.5) * row;
        let x0 = r.x + inner;
        let colour = s.colour.unwrap_or_else(|| Colour::palette(*i)).hex();
        match s.style {
            Style::Markers(shape) => {
                let mut d = String::new();
                marker_path(&mut d, shape, (x0 + sample / 2.0, yc), marker_radius(m));
                let _ = writeln!(
                    canvas.body,
                    "<path d=\"{d}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"{}\"/>",
                    num(1.2 * m.u)
                );
            }
            style => {
                let lw = 1.6 * m.u;
                let _ = writeln!(
                    canvas.body,
                    "<path d=\"M{} {y}H{}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"{}\" stroke-linecap=\"{}\"{}/>",
                    num(x0),
                    num(x0 + sample),
                    num(lw),
                    if style == Style::Solid { "butt" } else { "round" },
                    dash_attr(style, lw),
                    y = num(yc)
                );
            }
        }
        canvas.text(
            &s.label,
            size,
            x0 + sample + 0.5 * size,
            yc + 0.5 * m.cap * size,
            Anchor::Start,
            &paint,
        );
    }
}
