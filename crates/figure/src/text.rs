//! Text of a figure, drawn as glyph outlines of the embedded DejaVu Sans.
//!
//! The SVG that [`crate::to_svg`] writes contains no `<text>` element: every glyph that a
//! figure uses is written once, in font units, as a `<path>` in `<defs>`, and each
//! occurrence is a `<use>` of it with a transform. So the SVG looks the same in every
//! viewer, and the PNG rasterizer needs no font machinery and never looks up a system font.
//! The label itself stays readable in the file as the `aria-label` of its group.
//!
//! # Label markup
//!
//! Labels are plain Unicode (Greek letters, `−`, `×`, `·`, `π` and the like are in the font)
//! with a two-rule markup for the exponents and indices of physics:
//!
//! * `^{...}` and `_{...}` set their content as a superscript or subscript;
//!   `^x` and `_x` do it for the one character `x`: `F/(p l_p^2)`, `10^{-3}`, `L_{O}`.
//! * `\^`, `\_`, `\{`, `\}` and `\\` stand for the character itself.
//!
//! Scripts do not nest. Text is laid out left to right with the font's advances and its
//! `kern` table; there is no shaping beyond that (none is needed for Latin and Greek labels).

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::sync::OnceLock;

use crate::svg::{svg_number as num, xml_escape};

/// DejaVu Sans 2.37, from Debian's `fonts-dejavu-core`; licence in `assets/LICENSE-DejaVu.txt`.
static FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Size of a superscript or subscript relative to the surrounding text.
const SCRIPT_SCALE: f64 = 0.7;
/// Baseline shift of a superscript, in ems of the surrounding text (upwards).
const SUPER_RISE: f64 = 0.40;
/// Baseline shift of a subscript, in ems of the surrounding text (downwards).
const SUB_DROP: f64 = 0.18;

/// The parsed font and the metrics we use, shared by all figures.
struct Font {
    face: ttf_parser::Face<'static>,
    /// Font units per em (2048 for DejaVu Sans).
    units_per_em: f64,
}

fn font() -> &'static Font {
    static FONT: OnceLock<Font> = OnceLock::new();
    FONT.get_or_init(|| {
        // The bytes are compiled in; `text::tests::embedded_font_parses` guards this.
        let face = ttf_parser::Face::parse(FONT_BYTES, 0)
            .expect("the embedded DejaVu Sans is a valid TrueType font");
        let units_per_em = f64::from(face.units_per_em());
        Font { face, units_per_em }
    })
}

/// Height of capital letters in ems (DejaVu Sans: 0.729), used to centre text vertically.
pub(crate) fn cap_height_em() -> f64 {
    let f = font();
    f.face
        .capital_height()
        .map_or(0.73, |h| f64::from(h) / f.units_per_em)
}

/// Vertical position of a piece of text relative to its baseline.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Level {
    Normal,
    Super,
    Sub,
}

/// A run of characters at one level, as parsed from the label markup.
#[derive(Debug, PartialEq)]
struct Run {
    level: Level,
    text: String,
}

/// Splits a label into runs according to the markup described in the module docs.
fn parse_markup(label: &str) -> Vec<Run> {
    let mut runs: Vec<Run> = Vec::new();
    let push = |level: Level, c: char, runs: &mut Vec<Run>| match runs.last_mut() {
        Some(r) if r.level == level => r.text.push(c),
        _ => runs.push(Run {
            level,
            text: c.to_string(),
        }),
    };
    let mut chars = label.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' => {
                if let Some(&next) = chars.peek() {
                    if matches!(next, '^' | '_' | '{' | '}' | '\\') {
                        chars.next();
                        push(Level::Normal, next, &mut runs);
                        continue;
                    }
                }
                push(Level::Normal, '\\', &mut runs);
            }
            '^' | '_' => {
                let level = if c == '^' { Level::Super } else { Level::Sub };
                match chars.next() {
                    Some('{') => {
                        let mut closed = false;
                        while let Some(d) = chars.next() {
                            match d {
                                '}' => {
                                    closed = true;
                                    break;
                                }
                                '\\' => {
                                    if let Some(e) = chars.next() {
                                        push(level, e, &mut runs);
                                    }
                                }
                                _ => push(level, d, &mut runs),
                            }
                        }
                        let _ = closed; // an unclosed group runs to the end of the label
                    }
                    Some(d) => push(level, d, &mut runs),
                    None => push(Level::Normal, c, &mut runs),
                }
            }
            _ => push(Level::Normal, c, &mut runs),
        }
    }
    runs
}

/// The plain text of a label with the markup removed (`10^{-3}` gives `10-3`), for
/// tests and for estimating sizes.
#[cfg(test)]
pub(crate) fn plain(label: &str) -> String {
    parse_markup(label).into_iter().map(|r| r.text).collect()
}

/// One glyph placed relative to the origin of its text (on the baseline, y down).
struct PlacedGlyph {
    id: u16,
    x: f64,
    y: f64,
    /// Pixels per font unit.
    scale: f64,
}

/// A label laid out at a font size, with its origin at the left end of the baseline.
pub(crate) struct Layout {
    glyphs: Vec<PlacedGlyph>,
    /// Advance width in pixels.
    pub(crate) width: f64,
}

/// Lays out `label` at `size` pixels per em.
pub(crate) fn layout(label: &str, size: f64) -> Layout {
    let f = font();
    let kern = f.face.tables().kern;
    let mut glyphs = Vec::new();
    let mut pen = 0.0_f64;
    // The previous run if it was a script: (level, start, end), so that a superscript
    // right after a subscript (or the reverse) stacks above it, as in `l_p^2`.
    let mut last_script: Option<(Level, f64, f64)> = None;
    for run in parse_markup(label) {
        let stacked_on = match (last_script, run.level) {
            (Some((Level::Sub, start, end)), Level::Super)
            | (Some((Level::Super, start, end)), Level::Sub) => {
                pen = start;
                Some(end)
            }
            _ => None,
        };
        let run_start = pen;
        let (run_size, dy) = match run.level {
            Level::Normal => (size, 0.0),
            Level::Super => (size * SCRIPT_SCALE, -SUPER_RISE * size),
            Level::Sub => (size * SCRIPT_SCALE, SUB_DROP * size),
        };
        let scale = run_size / f.units_per_em;
        let mut previous: Option<ttf_parser::GlyphId> = None;
        for c in run.text.chars() {
            let id = f.face.glyph_index(c).unwrap_or(ttf_parser::GlyphId(0));
            if let (Some(left), Some(table)) = (previous, kern.as_ref()) {
                let k = table
                    .subtables
                    .into_iter()
                    .filter(|s| s.horizontal && !s.variable && !s.has_cross_stream)
                    .find_map(|s| s.glyphs_kerning(left, id));
                if let Some(k) = k {
                    pen += f64::from(k) * scale;
                }
            }
            glyphs.push(PlacedGlyph {
                id: id.0,
                x: pen,
                y: dy,
                scale,
            });
            pen += f64::from(f.face.glyph_hor_advance(id).unwrap_or(0)) * scale;
            previous = Some(id);
        }
        last_script = match run.level {
            Level::Normal => None,
            // A stacked pair is complete: a third script starts after both.
            _ if stacked_on.is_some() => None,
            level => Some((level, run_start, pen)),
        };
        if let Some(end) = stacked_on {
            pen = pen.max(end);
        }
    }
    Layout { glyphs, width: pen }
}

/// Advance width of `label` at `size` pixels per em.
pub(crate) fn width(label: &str, size: f64) -> f64 {
    layout(label, size).width
}

/// Horizontal anchoring of a label at its given point.
#[derive(Clone, Copy, PartialEq, Debug)]
pub(crate) enum Anchor {
    Start,
    Middle,
    End,
}

/// How a label is painted.
pub(crate) struct Paint<'a> {
    /// Fill colour, `#rrggbb`.
    pub(crate) fill: &'a str,
    /// A white outline under the glyphs, this many pixels wide, to keep the label readable
    /// over lines (0 for none).
    pub(crate) halo: f64,
    /// Rotation in degrees about the anchor point (−90 for a y-axis label).
    pub(crate) rotate: f64,
}

impl Default for Paint<'_> {
    fn default() -> Self {
        Paint {
            fill: "#000000",
            halo: 0.0,
            rotate: 0.0,
        }
    }
}

/// Collects the glyphs that a figure uses and writes `<use>` elements for its labels.
#[derive(Default)]
pub(crate) struct GlyphSet {
    used: BTreeSet<u16>,
}

impl GlyphSet {
    /// Appends to `out` a group drawing `label` at `size`, anchored at (`x`, `y`) on the
    /// baseline.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn draw(
        &mut self,
        out: &mut String,
        label: &str,
        size: f64,
        x: f64,
        y: f64,
        anchor: Anchor,
        paint: &Paint<'_>,
    ) {
        if label.is_empty() {
            return;
        }
        let lay = layout(label, size);
        let x0 = match anchor {
            Anchor::Start => 0.0,
            Anchor::Middle => -lay.width / 2.0,
            Anchor::End => -lay.width,
        };
        let _ = write!(
            out,
            "<g aria-label=\"{}\" fill=\"{}\"",
            xml_escape(label),
            paint.fill
        );
        let mut transform = format!("translate({} {})", num(x), num(y));
        if paint.rotate != 0.0 {
            let _ = write!(transform, " rotate({})", num(paint.rotate));
        }
        let _ = write!(out, " transform=\"{transform}\"");
        if paint.halo > 0.0 {
            // Each glyph is stroked in white under its fill (paint-order), so the halo of
            // one glyph never covers its neighbour's fill.
            let _ = write!(
                out,
                " stroke=\"#ffffff\" stroke-linejoin=\"round\" paint-order=\"stroke\""
            );
        }
        out.push('>');
        for g in &lay.glyphs {
            self.used.insert(g.id);
            let _ = write!(
                out,
                "<use xlink:href=\"#g{}\" transform=\"matrix({} 0 0 {} {} {})\"",
                g.id,
                num_fine(g.scale),
                num_fine(-g.scale),
                num(x0 + g.x),
                num(g.y)
            );
            if paint.halo > 0.0 {
                // The stroke width is in font units inside the glyph's transform.
                let _ = write!(out, " stroke-width=\"{}\"", num(paint.halo / g.scale));
            }
            out.push_str("/>");
        }
        out.push_str("</g>\n");
    }

    /// The `<path>` definitions, in font units with y up, of every glyph drawn so far.
    pub(crate) fn defs(&self) -> String {
        let f = font();
        let mut out = String::new();
        for &id in &self.used {
            let mut path = PathData(String::new());
            let _ = f.face.outline_glyph(ttf_parser::GlyphId(id), &mut path);
            let _ = writeln!(out, "<path id=\"g{id}\" d=\"{}\"/>", path.0.trim_end());
        }
        out
    }
}

/// Writes a number with up to 6 significant decimals (glyph scales are ~0.007).
fn num_fine(v: f64) -> String {
    if !v.is_finite() {
        return "0".to_owned();
    }
    let s = format!("{v:.7}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

/// SVG path data of a glyph outline, in font units.
struct PathData(String);

impl ttf_parser::OutlineBuilder for PathData {
    fn move_to(&mut self, x: f32, y: f32) {
        let _ = write!(self.0, "M{} {}", num(x.into()), num(y.into()));
    }
    fn line_to(&mut self, x: f32, y: f32) {
        let _ = write!(self.0, "L{} {}", num(x.into()), num(y.into()));
    }
    fn quad_to(&mut self, x1: f32, y1: f32, x: f32, y: f32) {
        let _ = write!(
            self.0,
            "Q{} {} {} {}",
            num(x1.into()),
            num(y1.into()),
            num(x.into()),
            num(y.into())
        );
    }
    fn curve_to(&mut self, x1: f32, y1: f32, x2: f32, y2: f32, x: f32, y: f32) {
        let _ = write!(
            self.0,
            "C{} {} {} {} {} {}",
            num(x1.into()),
            num(y1.into()),
            num(x2.into()),
            num(y2.into()),
            num(x.into()),
            num(y.into())
        );
    }
    fn close(&mut self) {
        self.0.push('Z');
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_font_parses_and_covers_physics_symbols() {
        let f = font();
        assert_eq!(f.units_per_em, 2048.0);
        for c in "δΔπτμλρψ−×·≈°ÅαβγΨ0123456789".chars() {
            assert!(f.face.glyph_index(c).is_some(), "no glyph for {c:?}");
        }
    }

    #[test]
    fn markup_sets_scripts_and_escapes() {
        let runs = parse_markup("F/(p l_p^2) 10^{-3} a\\_b");
        let levels: Vec<(Level, &str)> = runs.iter().map(|r| (r.level, r.text.as_str())).collect();
        assert_eq!(
            levels,
            vec![
                (Level::Normal, "F/(p l"),
                (Level::Sub, "p"),
                (Level::Super, "2"),
                (Level::Normal, ") 10"),
                (Level::Super, "-3"),
                (Level::Normal, " a_b"),
            ]
        );
        // Dangling markup is kept as text rather than lost.
        assert_eq!(plain("x^"), "x^");
        assert_eq!(plain("x^{unclosed"), "xunclosed");
    }

    #[test]
    fn widths_grow_with_text_and_size_and_scripts_are_smaller() {
        let w1 = width("Δ", 10.0);
        assert!(w1 > 0.0);
        assert!((width("ΔΔ", 10.0) - 2.0 * w1).abs() < 1e-9);
        assert!((width("Δ", 20.0) - 2.0 * w1).abs() < 1e-9);
        assert!(width("x^2", 10.0) < width("x2", 10.0));
        // A superscript after a subscript stacks above it.
        assert!(width("l_p^2", 10.0) < width("l_p", 10.0) + 0.1 * width("^2", 10.0));
        assert!((width("l_{pp}^2", 10.0) - width("l_{pp}", 10.0)).abs() < 1e-9);
        assert!(width("l_p^{22}", 10.0) > width("l_p", 10.0));
    }
}
