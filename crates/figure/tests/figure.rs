//! Tests of the figure writer through its public API.

use std::f64::consts::PI;
use std::path::PathBuf;

use resvg::tiny_skia::Pixmap;

use shellindent_figure::*;

/// A fresh, empty directory under the system's temporary directory, removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        let dir =
            std::env::temp_dir().join(format!("shellindent-figure-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("create scratch directory");
        Scratch(dir)
    }
    fn path(&self, file: &str) -> PathBuf {
        self.0.join(file)
    }
    fn entries(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(&self.0)
            .expect("list scratch directory")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn aria_labels(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).expect("the SVG is well-formed XML");
    doc.descendants()
        .filter_map(|n| n.attribute("aria-label").map(str::to_owned))
        .collect()
}

fn log_log_demo() -> Figure {
    let xs: Vec<f64> = (0..=40).map(|i| 10f64.powf(f64::from(i) / 10.0)).collect();
    let inset = Figure::new("", Axis::linear("Δ"), Axis::linear("F/Δ"))
        .with_series(Series::line(
            "",
            (1..=50)
                .map(|i| f64::from(i) / 5.0)
                .map(|x| (x, 1.99 + 1.0 / x)),
        ))
        .legend(None);
    Figure::new(
        "Force–indentation",
        Axis::log10("δ/δ_{*}").unit("m"),
        Axis::log10("F").unit("N"),
    )
    .with_series(Series::line(
        "F = 1.99 δ",
        xs.iter().map(|&x| (x, 1.99 * x)),
    ))
    .with_series(Series::line("F = π δ", xs.iter().map(|&x| (x, PI * x))).style(Style::Dashed))
    .with_series(Series::markers(
        "simulation",
        xs.iter().step_by(5).map(|&x| (x, 2.3 * x)),
        MarkerShape::Circle,
    ))
    .with_marker(Marker::new((100.0, 199.0), "Δ_{c} ≈ 2.52"))
    .with_inset(Inset::new(inset))
}

#[test]
fn svg_is_well_formed_and_contains_every_label() {
    let fig = log_log_demo();
    let svg = to_svg(&fig);
    let doc = roxmltree::Document::parse(&svg).expect("the SVG is well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    assert_eq!(root.attribute("width"), Some("600"));
    assert_eq!(root.attribute("height"), Some("450"));
    let labels = aria_labels(&svg);
    for want in [
        "Force–indentation",
        "δ/δ_{*} (m)",
        "F (N)",
        "F = 1.99 δ",
        "F = π δ",
        "simulation",
        "Δ_{c} ≈ 2.52",
        "Δ",
        "F/Δ",
    ] {
        assert!(
            labels.iter().any(|l| l == want),
            "no label {want:?} in {labels:?}"
        );
    }
    // Text is outlines: no <text>, and every <use> refers to a defined glyph.
    assert!(!svg.contains("<text"));
    let defined: Vec<&str> = doc
        .descendants()
        .filter_map(|n| n.attribute("id"))
        .collect();
    for u in doc.descendants().filter(|n| n.tag_name().name() == "use") {
        let href = u
            .attribute(("http://www.w3.org/1999/xlink", "href"))
            .expect("use has an xlink:href");
        assert!(
            defined.contains(&href.trim_start_matches('#')),
            "undefined glyph {href}"
        );
    }
}

#[test]
fn log_axis_over_four_decades_is_labelled_at_each_decade() {
    let fig = Figure::new("", Axis::log10("x").range(1.0, 1e4), Axis::linear("y"))
        .with_series(Series::line("", [(1.0, 0.0), (1e4, 1.0)]));
    let labels = aria_labels(&to_svg(&fig));
    for k in 0..=4 {
        let want = format!("10^{{{k}}}");
        assert!(labels.contains(&want), "no tick label {want} in {labels:?}");
    }
    assert!(!labels
        .iter()
        .any(|l| l == "10^{5}" || l == "10^{\u{2212}1}"));
}

/// The path data of the series drawn in `colour`.
fn series_path(svg: &str, colour: Colour) -> String {
    let doc = roxmltree::Document::parse(svg).expect("well-formed");
    let hex = colour.hex();
    doc.descendants()
        .filter(|n| n.tag_name().name() == "path" && n.attribute("stroke") == Some(hex.as_str()))
        .filter_map(|n| n.attribute("d").map(str::to_owned))
        .next()
        .unwrap_or_default()
}

#[test]
fn non_finite_and_out_of_domain_points_are_skipped() {
    let pts = vec![
        (1.0, 1.0),
        (2.0, f64::NAN),
        (3.0, 3.0),
        (4.0, 4.0),
        (f64::INFINITY, 5.0),
        (6.0, 6.0),
        (7.0, -7.0), // outside a log axis
        (8.0, 8.0),
        (9.0, 9.0),
    ];
    for scale in [Scale::Linear, Scale::Log10] {
        let y = Axis {
            scale,
            ..Axis::linear("y")
        };
        let fig = Figure::new("", Axis::linear("x"), y)
            .with_series(Series::line("data", pts.clone()).colour(Colour::VERMILLION))
            .with_series(
                Series::markers("marks", pts.clone(), MarkerShape::Diamond).colour(Colour::GREEN),
            );
        let svg = to_svg(&fig);
        for bad in ["NaN", "nan", "inf"] {
            assert!(!svg.contains(bad), "{bad} in the SVG");
        }
        let d = series_path(&svg, Colour::VERMILLION);
        // Linear: the pieces 3–4 and 6–7–8–9; log: 3–4 and 8–9 (7 is below the domain).
        let pieces = d.matches('M').count();
        let segments = d.matches('L').count();
        assert_eq!(pieces, 2, "{scale:?}: {d}");
        assert_eq!(
            segments,
            if scale == Scale::Linear { 4 } else { 2 },
            "{scale:?}: {d}"
        );
        let markers = series_path(&svg, Colour::GREEN).matches('M').count();
        assert_eq!(
            markers,
            if scale == Scale::Linear { 7 } else { 6 },
            "{scale:?}"
        );
    }
}

#[test]
fn dense_series_are_thinned_to_the_resolution() {
    let n = 200_000;
    let pts = (0..n).map(|i| {
        let x = f64::from(i) / f64::from(n);
        (x, (40.0 * x).sin())
    });
    let fig = Figure::new("", Axis::linear("x"), Axis::linear("y"))
        .with_series(Series::line("", pts).colour(Colour::ORANGE));
    let svg = to_svg(&fig);
    let d = series_path(&svg, Colour::ORANGE);
    let vertices = d.matches('L').count();
    assert!((500..20_000).contains(&vertices), "{vertices} vertices");
    assert_eq!(d.matches('M').count(), 1);
}

#[test]
fn degenerate_figures_still_give_valid_svg() {
    let huge = vec![
        (-1e308, 1e308),
        (1e308, -1e308),
        (0.0, f64::MAX),
        (f64::MIN_POSITIVE, 1.0),
    ];
    let cases = vec![
        Figure::new("", Axis::linear(""), Axis::linear("")),
        Figure::new("all invalid", Axis::log10("x"), Axis::log10("y"))
            .with_series(Series::line("nan", [(f64::NAN, f64::NAN)])),
        Figure::new("huge", Axis::linear("x"), Axis::linear("y"))
            .with_series(Series::line("h", huge.clone())),
        Figure::new("huge log", Axis::log10("x"), Axis::log10("y"))
            .with_series(Series::line("h", huge)),
        Figure::new(
            "bad range",
            Axis::log10("x").range(-1.0, 0.0),
            Axis::linear("y").range(f64::NAN, 1.0),
        )
        .with_series(Series::line("a", [(1.0, 1.0), (10.0, 2.0)])),
        Figure::new("tiny", Axis::linear("x"), Axis::linear("y")).size(10.0, 10.0),
        Figure::new("<&\"'>\u{1}", Axis::linear("a\\^b"), Axis::linear("^{")),
    ];
    for fig in &cases {
        let svg = to_svg(fig);
        roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{:?}: {e}", fig.title));
        assert!(
            !svg.contains("NaN") && !svg.contains("inf"),
            "{:?}",
            fig.title
        );
        // And it rasterizes.
        let fig = Figure {
            x: Axis {
                range: None,
                ..fig.x.clone()
            },
            y: Axis {
                range: None,
                ..fig.y.clone()
            },
            ..fig.clone()
        };
        render_png(&fig).unwrap_or_else(|e| panic!("{:?}: {e:#}", fig.title));
    }
}

/// Pixels darker than mid-grey in the rows `y0..y1` of a PNG.
fn dark_pixels(p: &Pixmap, y0: u32, y1: u32) -> usize {
    let w = p.width();
    (y0..y1)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let c = p.pixel(x, y).expect("inside");
            u32::from(c.red()) + u32::from(c.green()) + u32::from(c.blue()) < 3 * 128
        })
        .count()
}

#[test]
fn png_has_the_requested_size_and_its_text_is_rendered() {
    let dir = Scratch::new("png");
    let with_title = Figure::new("Embedded font", Axis::linear("x"), Axis::linear("y"))
        .with_series(Series::line("a", [(0.0, 0.0), (1.0, 1.0)]))
        .size(400.0, 300.0);
    // A blank title takes the same room but draws nothing.
    let mut without = with_title.clone();
    without.title = " ".to_owned();
    let (a, b) = (dir.path("title.png"), dir.path("plain.png"));
    write_png(&with_title, &a).expect("write PNG");
    write_png(&without, &b).expect("write PNG");
    let bytes = std::fs::read(&a).expect("read PNG");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let pa = Pixmap::load_png(&a).expect("decode PNG");
    let pb = Pixmap::load_png(&b).expect("decode PNG");
    assert_eq!((pa.width(), pa.height()), (800, 600));
    // The title strip (above the frame, which starts lower when there is a title) has
    // black glyph pixels only when there is a title: the font was rendered.
    let strip = (2.0 * 0.45 * 18.0) as u32..(2.0 * (0.45 * 18.0 + 0.8 * 1.05 * 18.0)) as u32;
    let with = dark_pixels(&pa, strip.start, strip.end);
    let none = dark_pixels(&pb, strip.start, strip.end);
    assert!(with > 200, "only {with} dark pixels in the title strip");
    assert_eq!(none, 0);
    // The x-axis label below the tick labels is drawn too.
    let h = pa.height();
    assert!(dark_pixels(&pa, h - 40, h) > 100);
    // The background is opaque white.
    let c = pa.pixel(1, 1).expect("inside");
    assert_eq!(
        (c.red(), c.green(), c.blue(), c.alpha()),
        (255, 255, 255, 255)
    );
}

#[test]
fn atomic_writes_leave_only_the_finished_files() {
    // The atomic write itself is tested in shellindent-files; here, that the figure
    // writers go through it.
    let dir = Scratch::new("atomic");
    let fig = log_log_demo();
    write_svg(&fig, dir.path("f.svg")).expect("SVG");
    write_png(&fig, dir.path("f.png")).expect("PNG");
    write_svg(&fig, dir.path("f.svg")).expect("SVG again");
    assert_eq!(dir.entries(), ["f.png", "f.svg"]);
    // A directory in the way of the rename: error, and the temporary is removed.
    std::fs::create_dir(dir.path("d.svg")).expect("mkdir");
    std::fs::write(dir.path("d.svg").join("x"), "x").expect("fill it");
    assert!(write_svg(&fig, dir.path("d.svg")).is_err());
    assert_eq!(dir.entries(), ["d.svg", "f.png", "f.svg"]);
}

#[test]
fn writing_into_a_missing_directory_is_an_error_naming_the_path() {
    let dir = Scratch::new("missing");
    let fig = log_log_demo();
    let target = |f: &str| dir.path("no/such/dir").join(f);
    let errors = [
        write_svg(&fig, target("a.svg")).expect_err("svg"),
        write_png(&fig, target("a.png")).expect_err("png"),
    ];
    for (e, name) in errors.iter().zip(["a.svg", "a.png"]) {
        let msg = format!("{e:#}");
        assert!(msg.contains(name), "{msg}");
    }
    assert!(dir.entries().is_empty());
}

#[test]
fn unusable_settings_are_refused_by_the_writers() {
    let dir = Scratch::new("check");
    let bad =
        [
            Figure::new("", Axis::log10("x").range(0.0, 10.0), Axis::linear("y")),
            Figure::new("", Axis::linear("x"), Axis::linear("y").range(2.0, 1.0)),
            Figure::new("", Axis::linear("x"), Axis::linear("y")).size(f64::NAN, 100.0),
            Figure {
                png_scale: 0.0,
                ..Figure::new("", Axis::linear("x"), Axis::linear("y"))
            },
            Figure::new("", Axis::linear("x"), Axis::linear("y")).with_inset(Inset::new(
                Figure::new("", Axis::log10("a").range(-1.0, 1.0), Axis::linear("b")),
            )),
        ];
    for (i, fig) in bad.iter().enumerate() {
        let e = write_png(fig, dir.path("x.png")).expect_err("refused");
        let msg = format!("{e:#}");
        assert!(msg.contains("x.png"), "{i}: {msg}");
    }
    let e = format!("{:#}", bad[0].check().expect_err("log range"));
    assert!(
        e.contains("x axis range (0, 10)") && e.contains("0 < low < high"),
        "{e}"
    );
    assert!(dir.entries().is_empty());
}

/// Writes the demonstration figure for looking at by eye:
/// `cargo test -p shellindent-figure --release -- --ignored figure_demo`, to the path in
/// `SHELLINDENT_FIGURE_DEMO` (default: `shellindent-figure-demo.png` in the temporary
/// directory), with its SVG beside it.
#[test]
#[ignore = "writes a demonstration figure to look at"]
fn figure_demo() {
    let png = std::env::var_os("SHELLINDENT_FIGURE_DEMO").map_or_else(
        || std::env::temp_dir().join("shellindent-figure-demo.png"),
        PathBuf::from,
    );
    let fig = demo_figure();
    write_png(&fig, &png).expect("write demo PNG");
    write_svg(&fig, png.with_extension("svg")).expect("write demo SVG");
    let stem = png
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let linear = png.with_file_name(format!("{stem}-linear.png"));
    write_png(&linear_demo_figure(), &linear).expect("write linear demo PNG");
    // One column of a journal page (8.6 cm at 300 dpi), 8-point labels.
    let small = png.with_file_name(format!("{stem}-column.png"));
    let column = Figure {
        font_size: 11.0,
        png_scale: 1016.0 / 340.0,
        ..demo_figure().size(340.0, 255.0)
    };
    write_png(&column, &small).expect("write column demo PNG");
    eprintln!(
        "wrote {}, {} and {}",
        png.display(),
        linear.display(),
        small.display()
    );
}

fn linear_demo_figure() -> Figure {
    // A profile-like plot in SI units with small numbers, every line style and marker.
    let r: Vec<f64> = (0..=100).map(|i| f64::from(i) * 2e-8).collect();
    let profile = |scale: f64| {
        move |&x: &f64| {
            (
                x,
                -scale * 1e-7 * (-(x / 6e-7).powi(2)).exp() + 0.2e-7 * x / 2e-6,
            )
        }
    };
    let shapes = [
        MarkerShape::Circle,
        MarkerShape::Square,
        MarkerShape::Triangle,
        MarkerShape::Diamond,
    ];
    let mut fig = Figure::new(
        "Indented shell profiles",
        Axis::linear("r").unit("m"),
        Axis::linear("w").unit("m"),
    )
    .with_series(Series::line("Δ = 5", r.iter().map(profile(1.0))))
    .with_series(Series::line("Δ = 10", r.iter().map(profile(2.0))).style(Style::Dashed))
    .with_series(Series::line("Δ = 20", r.iter().map(profile(3.0))).style(Style::Dotted))
    .with_series(Series::line("Δ = 40", r.iter().map(profile(4.0))).style(Style::DashDot));
    for (k, shape) in shapes.into_iter().enumerate() {
        let s = 1.0 + k as f64;
        let pts: Vec<(f64, f64)> = r
            .iter()
            .step_by(10)
            .map(profile(s))
            .map(|(x, y)| (x, y * 1.05))
            .collect();
        fig = fig.with_series(Series::markers("", pts, shape).colour(Colour::palette(k)));
    }
    fig.with_marker(Marker::new((0.0, -4e-7), "indenter").shape(MarkerShape::Circle, false))
}

fn demo_figure() -> Figure {
    // Force against indentation depth in the paper's units: the large-indentation law
    // F ≈ 1.99 Δ (tension field) and mirror buckling F = π Δ, with a marked threshold.
    let delta: Vec<f64> = (0..=60)
        .map(|i| 10f64.powf(-1.0 + f64::from(i) / 15.0))
        .collect();
    let measured: Vec<(f64, f64)> = delta
        .iter()
        .step_by(4)
        .skip(4)
        .map(|&d| (d, 1.99 * d * (1.0 + 0.6 / d.sqrt())))
        .collect();
    let inset = Figure::new("", Axis::linear("Δ"), Axis::linear("F/Δ"))
        .with_series(Series::line(
            "",
            (1..=80)
                .map(|i| f64::from(i) / 4.0)
                .map(|d| (d, 1.99 * (1.0 + 0.6 / d.sqrt()))),
        ))
        .with_series(
            Series::line("", [(0.0, 1.99), (20.0, 1.99)])
                .style(Style::Dotted)
                .colour(Colour::GREY),
        )
        .legend(None);
    Figure::new("", Axis::log10("Δ = δR/l_p^2"), Axis::log10("F/(p l_p^2)"))
        .with_series(Series::line(
            "F = 1.99 Δ (tension field)",
            delta.iter().map(|&d| (d, 1.99 * d)),
        ))
        .with_series(
            Series::line(
                "F = π Δ (mirror buckling)",
                delta.iter().map(|&d| (d, PI * d)),
            )
            .style(Style::Dashed),
        )
        .with_series(Series::markers("simulation", measured, MarkerShape::Circle))
        .with_marker(Marker::new((2.52, 1.99 * 2.52), "Δ_{c} ≈ 2.52"))
        .with_inset(Inset::new(inset))
}

/// Random figures, with values drawn from a mix of ordinary, extreme and invalid numbers:
/// the SVG always parses and never holds a non-finite number.
#[test]
fn random_figures_never_break_the_svg() {
    let mut state = 0x2545_F491_4F6C_DD1D_u64;
    let mut next = move || {
        // xorshift64*
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        state.wrapping_mul(0x2545_F491_4F6C_DD1D)
    };
    let specials = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        1e-300,
        1e300,
        -1e300,
        f64::MAX,
        f64::MIN_POSITIVE,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    let value = move |next: &mut dyn FnMut() -> u64| -> f64 {
        let r = next();
        match r % 4 {
            0 => specials[(r >> 8) as usize % specials.len()],
            1 => f64::from((r >> 16) as u32) / f64::from(u32::MAX) * 10.0,
            _ => {
                10f64.powf(f64::from((r >> 20) as u16) / 65535.0 * 40.0 - 20.0)
                    * if r & 256 == 0 { 1.0 } else { -1.0 }
            }
        }
    };
    for case in 0..150 {
        let scale = |bit: u64| {
            if bit == 0 {
                Scale::Linear
            } else {
                Scale::Log10
            }
        };
        let r = next();
        let mut x = Axis {
            scale: scale(r & 1),
            ..Axis::linear("x")
        };
        let mut y = Axis {
            scale: scale((r >> 1) & 1),
            ..Axis::linear("y_{0}")
        };
        if r & 4 != 0 {
            x.range = Some((value(&mut next), value(&mut next)));
        }
        if r & 8 != 0 {
            y.range = Some((value(&mut next), value(&mut next)));
        }
        let mut fig = Figure::new("random", x, y);
        for s in 0..(next() % 4) {
            let pts: Vec<(f64, f64)> = (0..(next() % 30))
                .map(|_| (value(&mut next), value(&mut next)))
                .collect();
            let style = [
                Style::Solid,
                Style::Dashed,
                Style::Markers(MarkerShape::Triangle),
            ][s as usize % 3];
            fig = fig.with_series(Series::line(format!("s{s}"), pts).style(style));
        }
        if next() % 2 == 0 {
            fig = fig.with_marker(Marker::new((value(&mut next), value(&mut next)), "m"));
        }
        let svg = to_svg(&fig);
        roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("case {case}: {e}"));
        assert!(!svg.contains("NaN") && !svg.contains("inf"), "case {case}");
    }
}

/// A legend placed to the right lies outside the plot area: beside every drawn point of the
/// data and inside the page, and the plot area is narrower by about its width.
#[test]
fn a_legend_to_the_right_covers_no_data() {
    let fig = |placement| {
        Figure::new("beside", Axis::linear("x"), Axis::linear("y"))
            .with_series(
                Series::line(
                    "a long label for the data",
                    (0..=50).map(|i| {
                        let x = f64::from(i) / 5.0;
                        (x, x.sin())
                    }),
                )
                .colour(Colour::BLUE),
            )
            .with_series(Series::line("second", [(0.0, 0.0), (10.0, 1.0)]))
            .size(900.0, 450.0)
            .legend(Some(placement))
    };
    let legend_rect = |svg: &str| -> (f64, f64, f64, f64) {
        let doc = roxmltree::Document::parse(svg).expect("well-formed");
        let r = doc
            .descendants()
            .find(|n| n.tag_name().name() == "rect" && n.attribute("fill-opacity") == Some("0.9"))
            .expect("the legend box");
        let a = |k: &str| r.attribute(k).expect(k).parse::<f64>().expect(k);
        (a("x"), a("y"), a("width"), a("height"))
    };
    let xs = |svg: &str| -> Vec<f64> {
        let d = series_path(svg, Colour::BLUE);
        let nums: Vec<f64> = d
            .split(['M', 'L', ' '])
            .filter(|t| !t.is_empty())
            .map(|t| t.parse().expect("number"))
            .collect();
        nums.iter().step_by(2).copied().collect()
    };
    let right = to_svg(&fig(Placement::Right));
    let (x, y, w, h) = legend_rect(&right);
    let data = xs(&right);
    assert!(data.len() > 40);
    let data_right = data.iter().copied().fold(f64::MIN, f64::max);
    assert!(data_right < x, "data up to {data_right}, legend from {x}");
    assert!(x + w <= 900.0 && y >= 0.0 && y + h <= 450.0);
    // inside a corner the data spans the whole width; beside it, that less the legend
    let inside = to_svg(&fig(Placement::TopLeft));
    let span = |v: &[f64]| v.iter().copied().fold(f64::MIN, f64::max) - v[0];
    let (full, narrowed) = (span(&xs(&inside)), span(&data));
    let taken = fig(Placement::Right).legend_width();
    assert!(taken > w && taken < 1.2 * w, "{taken} {w}");
    assert!(
        (full - narrowed - taken).abs() < 0.1 * w,
        "plot width {full} → {narrowed}, legend {taken}"
    );
}
