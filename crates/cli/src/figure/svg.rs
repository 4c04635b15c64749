//! Layout and drawing of a [`Figure`] as SVG.
//!
//! Coordinates: SVG user units, origin at the top left, y down. The plot area ("frame") is
//! what is left of the figure after margins measured from the actual tick labels, axis
//! labels and title. Data are mapped linearly (in value or in log10 of value) onto the
//! frame, clipped to it geometrically (Liang–Barsky) and again by a `clipPath`.

use std::fmt::Write as _;

use super::text::{self, Anchor, GlyphSet, Paint};
use super::ticks::{self, Ticks};
use super::{
    svg_number as num, xml_escape, Axis, Colour, Figure, MarkerShape, Placement, Scale, Style,
};

/// A rectangle in user units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Rect {
    pub(crate) x: f64,
    pub(crate) y: f64,
    pub(crate) w: f64,
    pub(crate) h: f64,
}

impl Rect {
    fn right(&self) -> f64 {
        self.x + self.w
    }
    fn bottom(&self) -> f64 {
        self.y + self.h
    }
    fn contains(&self, (x, y): (f64, f64)) -> bool {
        x >= self.x && x <= self.right() && y >= self.y && y <= self.bottom()
    }
    fn overlaps(&self, o: &Rect) -> bool {
        self.x < o.right() && o.x < self.right() && self.y < o.bottom() && o.y < self.bottom()
    }
    fn inside(&self, o: &Rect) -> bool {
        self.x >= o.x - 1e-6
            && self.y >= o.y - 1e-6
            && self.right() <= o.right() + 1e-6
            && self.bottom() <= o.bottom() + 1e-6
    }
    fn grow(&self, d: f64) -> Rect {
        Rect {
            x: self.x - d,
            y: self.y - d,
            w: self.w + 2.0 * d,
            h: self.h + 2.0 * d,
        }
    }
}

/// The SVG being written: the body, the glyphs it uses and other definitions.
struct Canvas {
    body: String,
    defs: String,
    glyphs: GlyphSet,
    next_id: usize,
}

impl Canvas {
    fn text(&mut self, label: &str, size: f64, x: f64, y: f64, anchor: Anchor, paint: &Paint<'_>) {
        self.glyphs
            .draw(&mut self.body, label, size, x, y, anchor, paint);
    }
}

/// The self-contained SVG document of `figure` (see the module documentation of `figure`).
pub fn to_svg(figure: &Figure) -> String {
    let w = positive_or(figure.width, 600.0);
    let h = positive_or(figure.height, 450.0);
    let mut canvas = Canvas {
        body: String::new(),
        defs: String::new(),
        glyphs: GlyphSet::default(),
        next_id: 0,
    };
    let _ = writeln!(
        canvas.body,
        "<rect width=\"{}\" height=\"{}\" fill=\"#ffffff\"/>",
        num(w),
        num(h)
    );
    draw_figure(
        &mut canvas,
        figure,
        Rect {
            x: 0.0,
            y: 0.0,
            w,
            h,
        },
        positive_or(figure.font_size, 18.0),
        0,
    );

    let mut out = String::with_capacity(canvas.body.len() + 40_000);
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" \
         version=\"1.1\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">",
        w = num(w),
        h = num(h)
    );
    if !figure.title.is_empty() {
        let _ = writeln!(out, "<title>{}</title>", xml_escape(&figure.title));
    }
    let _ = writeln!(
        out,
        "<desc>Drawn by shellindent {}. Text is drawn with outlines of the DejaVu Sans font \
         (Bitstream Vera and Arev licences; DejaVu changes are in the public domain).</desc>",
        env!("CARGO_PKG_VERSION")
    );
    out.push_str("<defs>\n");
    out.push_str(&canvas.glyphs.defs());
    out.push_str(&canvas.defs);
    out.push_str("</defs>\n");
    out.push_str(&canvas.body);
    out.push_str("</svg>\n");
    out
}

fn positive_or(v: f64, default: f64) -> f64 {
    if v.is_finite() && v > 0.0 {
        v.min(100_000.0)
    } else {
        default
    }
}

/// Maps data to the frame along one axis.
#[derive(Clone, Copy)]
struct AxisMap {
    scale: Scale,
    /// Transformed range ends (values, or log10 of values).
    t0: f64,
    t1: f64,
    /// Page coordinates of the range ends.
    p0: f64,
    p1: f64,
}

impl AxisMap {
    fn new(scale: Scale, (lo, hi): (f64, f64), p0: f64, p1: f64) -> Self {
        AxisMap {
            scale,
            t0: ticks::transform(scale, lo),
            t1: ticks::transform(scale, hi),
            p0,
            p1,
        }
    }

    /// The page coordinate of `v`, or `None` where it cannot be drawn.
    fn map(&self, v: f64) -> Option<f64> {
        if !v.is_finite() || (self.scale == Scale::Log10 && v <= 0.0) {
            return None;
        }
        let t = (ticks::transform(self.scale, v) - self.t0) / (self.t1 - self.t0);
        let p = self.p0 + t * (self.p1 - self.p0);
        p.is_finite().then_some(p)
    }
}

/// Whether a point can be placed on both axes.
fn drawable(x: &Axis, y: &Axis, (px, py): (f64, f64)) -> bool {
    let ok = |a: &Axis, v: f64| v.is_finite() && (a.scale == Scale::Linear || v > 0.0);
    ok(x, px) && ok(y, py)
}

/// The axis label with its unit and the power of ten taken out of the tick labels.
fn axis_title(axis: &Axis, factor: Option<i32>) -> String {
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

/// Sizes derived from the font size of one figure.
struct Metrics {
    label: f64,
    tick: f64,
    title: f64,
    legend: f64,
    /// Line-width unit: 1 at an 18-unit font.
    u: f64,
    cap: f64,
}

impl Metrics {
    fn new(font: f64) -> Self {
        Metrics {
            label: font,
            tick: 0.85 * font,
            title: 1.05 * font,
            legend: 0.85 * font,
            u: font / 18.0,
            cap: text::cap_height_em(),
        }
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

fn draw_figure(canvas: &mut Canvas, fig: &Figure, outer: Rect, font: f64, depth: usize) {
    let m = Metrics::new(font);

    // Ranges and ticks.
    let pts = || {
        fig.series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .chain(fig.markers.iter().map(|k| k.at))
    };
    let ok_pts = || pts().filter(|&p| drawable(&fig.x, &fig.y, p));
    let xr = ticks::resolve_range(fig.x.scale, fig.x.range, ok_pts().map(|p| p.0));
    let yr = ticks::resolve_range(fig.y.scale, fig.y.range, ok_pts().map(|p| p.1));
    let xt = ticks::ticks(fig.x.scale, xr.0, xr.1);
    let yt = ticks::ticks(fig.y.scale, yr.0, yr.1);
    let xlabel = axis_title(&fig.x, xt.factor_exponent);
    let ylabel = axis_title(&fig.y, yt.factor_exponent);

    // Margins from what has to fit around the frame.
    let pad = 0.45 * m.label;
    let gap = 0.4 * m.tick;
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
    let top = if fig.title.is_empty() {
        pad.max(0.6 * m.tick)
    } else {
        pad + 1.25 * m.title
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
    if !(frame.w > 4.0 * m.label && frame.h > 3.0 * m.label) {
        return; // too small to draw a plot into
    }
    let xm = AxisMap::new(fig.x.scale, xr, frame.x, frame.right());
    let ym = AxisMap::new(fig.y.scale, yr, frame.bottom(), frame.y);
    let to_page = |(x, y): (f64, f64)| -> Option<(f64, f64)> { Some((xm.map(x)?, ym.map(y)?)) };

    // Data, clipped to the frame.
    let clip_id = canvas.next_id;
    canvas.next_id += 1;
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
    let marker_r = 0.21 * m.label;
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
                let d = polyline(&page, &frame, &mut samples);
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
    let mut marked: Vec<((f64, f64), &super::Marker)> = Vec::new();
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

    draw_frame_and_ticks(canvas, &frame, &xm, &ym, &xt, &yt, &m);

    // Axis labels and title.
    let axis_paint = Paint::default();
    if !xlabel.is_empty() {
        let baseline = frame.bottom() + gap + m.tick + 0.4 * m.label + 0.78 * m.label;
        canvas.text(
            &xlabel,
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
            &ylabel,
            m.label,
            baseline,
            frame.y + frame.h / 2.0,
            Anchor::Middle,
            &paint,
        );
    }
    if !fig.title.is_empty() {
        let baseline = outer.y + pad + 0.8 * m.title;
        canvas.text(
            &fig.title,
            m.title,
            frame.x + frame.w / 2.0,
            baseline,
            Anchor::Middle,
            &axis_paint,
        );
    }

    // Things placed inside the frame, each avoiding data and what was placed before.
    let margin = 0.45 * m.legend;
    let mut taken: Vec<Rect> = Vec::new();
    if let (Some(inset), 0) = (&fig.inset, depth) {
        let size = (
            inset.width.clamp(0.05, 1.0) * frame.w,
            inset.height.clamp(0.05, 1.0) * frame.h,
        );
        let order = [
            Placement::BottomRight,
            Placement::TopLeft,
            Placement::TopRight,
            Placement::BottomLeft,
        ];
        let r = place(
            inset.placement,
            &order,
            &frame,
            size,
            margin,
            &samples,
            &taken,
        );
        let _ = writeln!(
            canvas.body,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#ffffff\"/>",
            num(r.x),
            num(r.y),
            num(r.w),
            num(r.h)
        );
        let inset_font = font * inset.font_scale.clamp(0.3, 1.0);
        draw_figure(canvas, &inset.figure, r, inset_font, depth + 1);
        taken.push(r);
    }
    for (p, k) in marked {
        if k.label.is_empty() {
            continue;
        }
        let r = draw_marker_label(
            canvas,
            p,
            &k.label,
            marker_r * 1.15,
            &m,
            &frame,
            &samples,
            &taken,
        );
        taken.push(r);
    }
    if let Some(placement) = fig.legend {
        draw_legend(canvas, fig, placement, &frame, &m, margin, &samples, &taken);
    }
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
fn dash_attr(style: Style, w: f64) -> String {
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
fn marker_path(d: &mut String, shape: MarkerShape, (x, y): (f64, f64), r: f64) {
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

#[allow(clippy::too_many_arguments)]
fn draw_frame_and_ticks(
    canvas: &mut Canvas,
    frame: &Rect,
    xm: &AxisMap,
    ym: &AxisMap,
    xt: &Ticks,
    yt: &Ticks,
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
    let gap = 0.4 * m.tick;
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

/// Number of `samples` inside `r`.
fn coverage(r: &Rect, samples: &[(f64, f64)]) -> usize {
    samples.iter().filter(|p| r.contains(**p)).count()
}

/// A rectangle of `size` in a corner of `frame` (inset by `margin`): the one asked for, or
/// for [`Placement::Auto`] the first of `order` with the least data under it, avoiding the
/// rectangles already `taken`.
fn place(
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
            Placement::TopLeft | Placement::TopRight | Placement::Auto => frame.y + margin,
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

/// Draws the label of a marked point beside it and returns the rectangle it covers.
#[allow(clippy::too_many_arguments)]
fn draw_marker_label(
    canvas: &mut Canvas,
    (x, y): (f64, f64),
    label: &str,
    r: f64,
    m: &Metrics,
    frame: &Rect,
    samples: &[(f64, f64)],
    taken: &[Rect],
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

#[allow(clippy::too_many_arguments)]
fn draw_legend(
    canvas: &mut Canvas,
    fig: &Figure,
    placement: Placement,
    frame: &Rect,
    m: &Metrics,
    margin: f64,
    samples: &[(f64, f64)],
    taken: &[Rect],
) {
    let entries: Vec<(usize, &super::Series)> = fig
        .series
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.label.is_empty())
        .collect();
    if entries.is_empty() {
        return;
    }
    let size = m.legend;
    let row = 1.4 * size;
    let sample = 2.2 * size;
    let inner = 0.5 * size;
    let label_w = entries
        .iter()
        .map(|(_, s)| text::width(&s.label, size))
        .fold(0.0, f64::max);
    let w = inner + sample + 0.5 * size + label_w + inner;
    let h = entries.len() as f64 * row + 2.0 * 0.3 * size;
    let order = [
        Placement::TopLeft,
        Placement::TopRight,
        Placement::BottomRight,
        Placement::BottomLeft,
    ];
    let r = place(placement, &order, frame, (w, h), margin, samples, taken);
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
                marker_path(&mut d, shape, (x0 + sample / 2.0, yc), 0.21 * m.label);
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

    #[test]
    fn axis_titles_carry_units_and_factors() {
        let a = Axis::linear("δ").unit("m");
        assert_eq!(axis_title(&a, None), "δ (m)");
        assert_eq!(axis_title(&a, Some(-6)), "δ (10^{\u{2212}6} m)");
        assert_eq!(axis_title(&Axis::linear("F"), Some(3)), "F (×10^{3})");
        assert_eq!(axis_title(&Axis::linear("Δ"), None), "Δ");
    }
}
