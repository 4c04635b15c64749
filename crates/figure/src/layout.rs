//! Layout: rectangles in SVG user units, the sizes that follow from the font size, the
//! margins around the plot area ("frame"), and the placement of an inset, the legend and
//! point labels inside the frame where they cover the least data.
//!
//! Coordinates: SVG user units, origin at the top left, y down. The frame is what is left
//! of the figure after margins measured from the actual tick labels, axis labels and title.

use crate::text;
use crate::ticks::Ticks;
use crate::Placement;

/// A rectangle in user units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Rect {
    pub(crate) x: f64,
    pub(crate) y: f64,
    pub(crate) w: f64,
    pub(crate) h: f64,
}

impl Rect {
    pub(crate) fn right(&self) -> f64 {
        self.x + self.w
    }
    pub(crate) fn bottom(&self) -> f64 {
        self.y + self.h
    }
    pub(crate) fn contains(&self, (x, y): (f64, f64)) -> bool {
        x >= self.x && x <= self.right() && y >= self.y && y <= self.bottom()
    }
    pub(crate) fn overlaps(&self, o: &Rect) -> bool {
        self.x < o.right() && o.x < self.right() && self.y < o.bottom() && o.y < self.bottom()
    }
    pub(crate) fn inside(&self, o: &Rect) -> bool {
        self.x >= o.x - 1e-6
            && self.y >= o.y - 1e-6
            && self.right() <= o.right() + 1e-6
            && self.bottom() <= o.bottom() + 1e-6
    }
    pub(crate) fn grow(&self, d: f64) -> Rect {
        Rect {
            x: self.x - d,
            y: self.y - d,
            w: self.w + 2.0 * d,
            h: self.h + 2.0 * d,
        }
    }
}

/// `v` where it is a usable size (finite, > 0, at most 100000), else `default`.
pub(crate) fn positive_or(v: f64, default: f64) -> f64 {
    if v.is_finite() && v > 0.0 {
        v.min(100_000.0)
    } else {
        default
    }
}

/// Sizes derived from the font size of one figure.
pub(crate) struct Metrics {
    pub(crate) label: f64,
    pub(crate) tick: f64,
    pub(crate) title: f64,
    pub(crate) legend: f64,
    /// Line-width unit: 1 at an 18-unit font.
    pub(crate) u: f64,
    /// Cap height, in ems.
    pub(crate) cap: f64,
    /// Padding at the figure's edges.
    pub(crate) pad: f64,
    /// Between the frame and the tick labels.
    pub(crate) gap: f64,
}

impl Metrics {
    pub(crate) fn new(font: f64) -> Self {
        let (label, tick) = (font, 0.85 * font);
        Metrics {
            label,
            tick,
            title: 1.05 * font,
            legend: 0.85 * font,
            u: font / 18.0,
            cap: text::cap_height_em(),
            pad: 0.45 * label,
            gap: 0.4 * tick,
        }
    }
}

/// The frame inside `outer`: what is left after the margins that the tick labels of `yt`
/// (left), of `xt` (the last one's overhang, right), the axis labels and a title need, or
/// `None` where that is too small to draw a plot into.
pub(crate) fn frame(
    outer: Rect,
    m: &Metrics,
    (xt, yt): (&Ticks, &Ticks),
    (xlabel, ylabel): (&str, &str),
    has_title: bool,
) -> Option<Rect> {
    let (pad, gap) = (m.pad, m.gap);
    let y_tick_w = yt
        .major
        .iter()
        .filter(|t| !t.label.is_empty())
        .map(|t| text::width(&t.label, m.tick))
        .fold(0.0, f64::max);
    let left =
        pad + if ylabel.is_empty() {
            0.0
        } else {
            1.05 * m.label + 0.35 * m.label
        } + y_tick_w
            + gap;
    let bottom = pad
        + gap
        + m.tick
        + if xlabel.is_empty() {
            0.0
        } else {
            0.4 * m.label + 1.0 * m.label
        };
    let top = if has_title {
        pad + 1.25 * m.title
    } else {
        pad.max(0.6 * m.tick)
    };
    let last_x_label = xt.major.iter().rev().find(|t| !t.label.is_empty());
    let right =
        pad.max(last_x_label.map_or(0.0, |t| 0.5 * text::width(&t.label, m.tick) + 0.35 * m.tick));
    let frame = Rect {
        x: outer.x + left,
        y: outer.y + top,
        w: outer.w - left - right,
        h: outer.h - top - bottom,
    };
    (frame.w > 4.0 * m.label && frame.h > 3.0 * m.label).then_some(frame)
}

/// Number of `samples` inside `r`.
pub(crate) fn coverage(r: &Rect, samples: &[(f64, f64)]) -> usize {
    samples.iter().filter(|p| r.contains(**p)).count()
}

/// A rectangle of `size` in a corner of `frame` (inset by `margin`): the one asked for, or
/// for [`Placement::Auto`] the first of `order` with the least data under it, avoiding the
/// rectangles already `taken`.
pub(crate) fn place(
    placement: Placement,
    order: &[Placement],
    frame: &Rect,
    (w, h): (f64, f64),
    margin: f64,
    samples: &[(f64, f64)],
    taken: &[Rect],
) -> Rect {
    let corner = |p: Placement| {
        let x = match p {
            Placement::TopLeft | Placement::BottomLeft => frame.x + margin,
            _ => frame.right() - margin - w,
        };
        let y = match p {
            Placement::TopLeft | Placement::TopRight | Placement::Right | Placement::Auto => {
                frame.y + margin
            }
            _ => frame.bottom() - margin - h,
        };
        Rect { x, y, w, h }
    };
    if placement != Placement::Auto {
        return corner(placement);
    }
    let score =
        |r: &Rect| coverage(r, samples) + 100_000 * taken.iter().filter(|t| t.overlaps(r)).count();
    order
        .iter()
        .map(|&p| corner(p))
        .enumerate()
        .min_by_key(|(i, r)| (score(r), *i))
        .map_or_else(|| corner(Placement::TopRight), |(_, r)| r)
}
