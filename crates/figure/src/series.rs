//! The data of a figure and how it is drawn: [`Series`] (lines or markers) and marked
//! points ([`Marker`]) in a [`Style`] and a [`Colour`], mapped onto the frame, clipped to it
//! geometrically (Liang–Barsky) and again by a `clipPath`.

use std::fmt::Write as _;

use crate::layout::{Metrics, Rect};
use crate::svg::{svg_number as num, Canvas};
use crate::Figure;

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
}

/// What the data drawn in the frame leave for the things placed over them.
pub(crate) struct Drawn<'a> {
    /// Points along the drawn lines and around the markers, which labels, the legend and
    /// an inset should not cover.
    pub(crate) samples: Vec<(f64, f64)>,
    /// The marked points inside the frame, at their page position.
    pub(crate) marked: Vec<((f64, f64), &'a Marker)>,
}

/// The radius of a series marker.
pub(crate) fn marker_radius(m: &Metrics) -> f64 {
    0.21 * m.label
}

/// Draws the series and the marked points of `fig` clipped to `frame`, with `to_page`
/// mapping data to the page.
pub(crate) fn draw_data<'a>(
    canvas: &mut Canvas,
    fig: &'a Figure,
    frame: &Rect,
    to_page: impl Fn((f64, f64)) -> Option<(f64, f64)>,
    m: &Metrics,
) -> Drawn<'a> {
    let clip_id = canvas.next_id();
    let _ = writeln!(
        canvas.defs,
        "<clipPath id=\"clip{clip_id}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath>",
        num(frame.x),
        num(frame.y),
        num(frame.w),
        num(frame.h)
    );
    let _ = writeln!(canvas.body, "<g clip-path=\"url(#clip{clip_id})\">");
    let mut samples: Vec<(f64, f64)> = Vec::new();
    let series_lw = 1.6 * m.u;
    let marker_r = marker_radius(m);
    for (i, s) in fig.series.iter().enumerate() {
        let colour = s.colour.unwrap_or_else(|| Colour::palette(i)).hex();
        let page: Vec<Option<(f64, f64)>> = s.points.iter().map(|&p| to_page(p)).collect();
        match s.style {
            Style::Markers(shape) => {
                let mut d = String::new();
                let area = frame.grow(marker_r);
                for p in page.iter().flatten().filter(|p| area.contains(**p)) {
                    marker_path(&mut d, shape, *p, marker_r);
                    push_marker_samples(&mut samples, *p, marker_r);
                }
                if !d.is_empty() {
                    let _ = writeln!(
                        canvas.body,
                        "<path d=\"{d}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"{}\"/>",
                        num(1.2 * m.u)
                    );
                }
            }
            style => {
                let d = polyline(&page, frame, &mut samples);
                if !d.is_empty() {
                    let _ =
                        writeln!(
                        canvas.body,
                        "<path d=\"{d}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"{}\" \
                         stroke-linejoin=\"round\" stroke-linecap=\"{}\"{}/>",
                        num(series_lw),
                        if style == Style::Solid { "butt" } else { "round" },
                        dash_attr(style, series_lw)
                    );
                }
            }
        }
    }
    // Marked points.
    let mut marked: Vec<((f64, f64), &Marker)> = Vec::new();
    for k in &fig.markers {
        if let Some(p) = to_page(k.at).filter(|p| frame.contains(*p)) {
            let mut d = String::new();
            marker_path(&mut d, k.shape, p, marker_r * 1.15);
            let colour = k.colour.hex();
            let fill = if k.filled { colour.as_str() } else { "#ffffff" };
            let _ = writeln!(
                canvas.body,
                "<path d=\"{d}\" fill=\"{fill}\" stroke=\"{colour}\" stroke-width=\"{}\"/>",
                num(1.2 * m.u)
            );
            push_marker_samples(&mut samples, p, marker_r * 1.15);
            marked.push((p, k));
        }
    }
    canvas.body.push_str("</g>\n");
    Drawn { samples, marked }
}

/// The centre and the outline of a marker of radius `r` at `p`, as points that labels and
/// the legend should not cover.
fn push_marker_samples(samples: &mut Vec<(f64, f64)>, (x, y): (f64, f64), r: f64) {
    samples.push((x, y));
    for (dx, dy) in [
        (-1.0, -1.0),
        (0.0, -1.0),
        (1.0, -1.0),
        (-1.0, 0.0),
        (1.0, 0.0),
        (-1.0, 1.0),
        (0.0, 1.0),
        (1.0, 1.0),
    ] {
        samples.push((x + dx * r, y + dy * r));
    }
}

/// Path data for a polyline through `page` (breaking at `None`), clipped to `frame`; pushes
/// points along the drawn segments, a few units apart, to `samples`.
///
/// Vertices closer than [`MIN_STEP`] to the last written one are dropped (the end of each
/// piece is always written), so a series of a million points gives a path of about as
/// many vertices as the frame is wide.
fn polyline(page: &[Option<(f64, f64)>], frame: &Rect, samples: &mut Vec<(f64, f64)>) -> String {
    let mut d = String::new();
    // End of the last drawn segment, the last vertex written, and a vertex held back.
    let mut pen: Option<(f64, f64)> = None;
    let mut written = (0.0, 0.0);
    let mut held: Option<(f64, f64)> = None;
    let flush = |d: &mut String, held: &mut Option<(f64, f64)>| {
        if let Some(p) = held.take() {
            let _ = write!(d, "L{} {}", num(p.0), num(p.1));
        }
    };
    for w in page.windows(2) {
        let clipped = match (w[0], w[1]) {
            (Some(a), Some(b)) => clip_segment(a, b, frame),
            _ => None,
        };
        let Some((ca, cb)) = clipped else {
            flush(&mut d, &mut held);
            pen = None;
            continue;
        };
        if pen != Some(ca) {
            flush(&mut d, &mut held);
            let _ = write!(d, "M{} {}", num(ca.0), num(ca.1));
            written = ca;
        }
        if (cb.0 - written.0).hypot(cb.1 - written.1) >= MIN_STEP {
            held = None;
            let _ = write!(d, "L{} {}", num(cb.0), num(cb.1));
            written = cb;
        } else {
            held = Some(cb);
        }
        pen = Some(cb);
        let len = (cb.0 - ca.0).hypot(cb.1 - ca.1);
        let n = ((len / 3.0).ceil() as usize).clamp(1, 400);
        for j in 0..=n {
            let t = j as f64 / n as f64;
            samples.push((ca.0 + t * (cb.0 - ca.0), ca.1 + t * (cb.1 - ca.1)));
        }
    }
    flush(&mut d, &mut held);
    d
}

/// Smallest distance, in user units, between consecutive vertices written for a line.
const MIN_STEP: f64 = 0.25;

/// The part of the segment `a`–`b` inside `r` (Liang & Barsky 1984), or `None`.
///
/// A clipped end lies exactly on the edge that clipped it, and its other coordinate is
/// interpolated from the nearer endpoint, so that far-away points (a fixed range much
/// narrower than the data) lose no precision.
fn clip_segment(a: (f64, f64), b: (f64, f64), r: &Rect) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    if !(dx.is_finite() && dy.is_finite()) {
        return None;
    }
    // (p, q, edge): the parameter t of the crossing is q / p; edge = (is x edge, position).
    let edges = [
        (-dx, a.0 - r.x, (true, r.x)),
        (dx, r.right() - a.0, (true, r.right())),
        (-dy, a.1 - r.y, (false, r.y)),
        (dy, r.bottom() - a.1, (false, r.bottom())),
    ];
    let mut t0 = 0.0_f64;
    let mut t1 = 1.0_f64;
    let mut e0: Option<(bool, f64)> = None;
    let mut e1: Option<(bool, f64)> = None;
    for (p, q, edge) in edges {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                if t > t0 {
                    t0 = t;
                    e0 = Some(edge);
                }
            } else if t < t1 {
                t1 = t;
                e1 = Some(edge);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    let on_edge = |edge: Option<(bool, f64)>, end: (f64, f64)| -> (f64, f64) {
        match edge {
            None => end,
            Some((true, x)) => {
                let near = if (x - a.0).abs() <= (x - b.0).abs() {
                    a
                } else {
                    b
                };
                (
                    x,
                    (near.1 + (x - near.0) * (dy / dx)).clamp(r.y, r.bottom()),
                )
            }
            Some((false, y)) => {
                let near = if (y - a.1).abs() <= (y - b.1).abs() {
                    a
                } else {
                    b
                };
                ((near.0 + (y - near.1) * (dx / dy)).clamp(r.x, r.right()), y)
            }
        }
    };
    let (ca, cb) = (on_edge(e0, a), on_edge(e1, b));
    (ca.0.is_finite() && ca.1.is_finite() && cb.0.is_finite() && cb.1.is_finite())
        .then_some((ca, cb))
}

/// `stroke-dasharray` for a line style, scaled with the line width `w` (the dashes have
/// round caps, which lengthen each by `w`).
pub(crate) fn dash_attr(style: Style, w: f64) -> String {
    let pattern: &[f64] = match style {
        Style::Solid | Style::Markers(_) => return String::new(),
        Style::Dashed => &[3.2, 3.0],
        Style::Dotted => &[0.05, 2.4],
        Style::DashDot => &[3.2, 2.4, 0.05, 2.4],
    };
    let list: Vec<String> = pattern.iter().map(|k| num_dash(k * w)).collect();
    format!(" stroke-dasharray=\"{}\"", list.join(" "))
}

fn num_dash(v: f64) -> String {
    // Dots need a short but non-zero dash; keep three decimals for them.
    let s = format!("{:.3}", v.max(0.01));
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// Appends the path of a marker of radius `r` centred at `p`.
pub(crate) fn marker_path(d: &mut String, shape: MarkerShape, (x, y): (f64, f64), r: f64) {
    match shape {
        MarkerShape::Circle => {
            let _ = write!(
                d,
                "M{} {}a{r} {r} 0 1 0 {dd} 0a{r} {r} 0 1 0 -{dd} 0Z",
                num(x - r),
                num(y),
                r = num(r),
                dd = num(2.0 * r)
            );
        }
        MarkerShape::Square => {
            let s = 0.9 * r;
            let _ = write!(
                d,
                "M{} {}h{e}v{e}h-{e}Z",
                num(x - s),
                num(y - s),
                e = num(2.0 * s)
            );
        }
        MarkerShape::Triangle => {
            let s = 1.2 * r;
            let _ = write!(
                d,
                "M{} {}L{} {}L{} {}Z",
                num(x),
                num(y - s),
                num(x + 0.866 * s),
                num(y + 0.5 * s),
                num(x - 0.866 * s),
                num(y + 0.5 * s)
            );
        }
        MarkerShape::Diamond => {
            let s = 1.2 * r;
            let _ = write!(
                d,
                "M{} {}L{} {}L{} {}L{} {}Z",
                num(x),
                num(y - s),
                num(x + 0.8 * s),
                num(y),
                num(x),
                num(y + s),
                num(x - 0.8 * s),
                num(y)
            );
        }
    }
}
#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_keeps_the_inside_part() {
        let r = Rect {
            x: 0.0,
            y: 0.0,
            w: 10.0,
            h: 10.0,
        };
        assert_eq!(
            clip_segment((-5.0, 5.0), (15.0, 5.0), &r),
            Some(((0.0, 5.0), (10.0, 5.0)))
        );
        assert_eq!(clip_segment((-5.0, -5.0), (-1.0, 20.0), &r), None);
        assert_eq!(
            clip_segment((1.0, 1.0), (2.0, 2.0), &r),
            Some(((1.0, 1.0), (2.0, 2.0)))
        );
        assert_eq!(clip_segment((-1e308, 5.0), (1e308, 5.0), &r), None);
        let (a, b) = clip_segment((-1e300, 5.0), (5.0, 5.0), &r).expect("crosses");
        assert_eq!((a, b), ((0.0, 5.0), (5.0, 5.0)));
    }
}
