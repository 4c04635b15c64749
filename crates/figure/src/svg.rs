//! The SVG document of a [`Figure`]: the page, the figure drawn into it (with its inset),
//! the glyph definitions, and the escaping and number format of what is written.

use std::fmt::Write as _;

use crate::axes::{self, axis_title, drawable, AxisMap};
use crate::layout::{self, positive_or, Metrics, Rect};
use crate::legend;
use crate::series::{self, Drawn};
use crate::text::{Anchor, GlyphSet, Paint};
use crate::ticks;
use crate::{Figure, Placement};

use self::svg_number as num;

/// The SVG being written: the body, the glyphs it uses and other definitions.
pub(crate) struct Canvas {
    pub(crate) body: String,
    pub(crate) defs: String,
    glyphs: GlyphSet,
    next_id: usize,
}

impl Canvas {
    /// A new id for a definition (a `clipPath`).
    pub(crate) fn next_id(&mut self) -> usize {
        let id = self.next_id;
        self.next_id += 1;
        id
    }

    /// Draws `label` (markup, see [`crate::text`]) at `size` with its anchor at `(x, y)`.
    pub(crate) fn text(
        &mut self,
        label: &str,
        size: f64,
        x: f64,
        y: f64,
        anchor: Anchor,
        paint: &Paint<'_>,
    ) {
        self.glyphs
            .draw(&mut self.body, label, size, x, y, anchor, paint);
    }
}

/// The self-contained SVG document of `figure` (see the crate documentation).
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

/// Draws `fig` into `outer`; `depth` is 0 for a figure and 1 for its inset (an inset's own
/// inset is not drawn).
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

    // Margins from what has to fit around the frame; a legend to the right of it takes its
    // width off the page first.
    let beside = (depth == 0 && fig.legend == Some(Placement::Right))
        .then(|| legend::legend_size(fig, &m))
        .flatten();
    let plot_outer = match beside {
        Some((w, _)) => Rect {
            w: (outer.w - w - m.pad).max(0.0),
            ..outer
        },
        None => outer,
    };
    let Some(frame) = layout::frame(
        plot_outer,
        &m,
        (&xt, &yt),
        (&xlabel, &ylabel),
        !fig.title.is_empty(),
    ) else {
        return; // too small to draw a plot into
    };
    let xm = AxisMap::new(fig.x.scale, xr, frame.x, frame.right());
    let ym = AxisMap::new(fig.y.scale, yr, frame.bottom(), frame.y);
    let to_page = |(x, y): (f64, f64)| -> Option<(f64, f64)> { Some((xm.map(x)?, ym.map(y)?)) };

    // Data, clipped to the frame.
    let Drawn { samples, marked } = series::draw_data(canvas, fig, &frame, to_page, &m);
    axes::draw_frame_and_ticks(canvas, &frame, (&xm, &ym), (&xt, &yt), &m);
    axes::draw_axis_labels(
        canvas,
        &plot_outer,
        &frame,
        &m,
        (&xlabel, &ylabel),
        &fig.title,
    );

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
        let r = layout::place(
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
        let r = legend::draw_marker_label(
            canvas,
            p,
            &k.label,
            series::marker_radius(&m) * 1.15,
            &m,
            &frame,
            (&samples, &taken),
        );
        taken.push(r);
    }
    if let Some(placement) = fig.legend {
        legend::draw_legend(
            canvas,
            fig,
            placement,
            (&frame, &outer),
            (&m, margin),
            (&samples, &taken),
        );
    }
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
