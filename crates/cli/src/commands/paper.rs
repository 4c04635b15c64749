//! `shellindent paper`: the paper's figures 2–4 and its table of constants, from the
//! theory models.

use crate::output::Progress;
use anyhow::{bail, Context, Result};
use clap::Args;
use serde_json::json;
use shellindent_figure::{
    write_png, write_svg, Axis, Colour, Figure, Inset, Marker, MarkerShape, Placement, Series,
    Style,
};
use shellindent_files::{write_atomic, write_csv};
use shellindent_theory::asymptotics::Constants;
use shellindent_theory::membrane::{MembraneShell, MembraneSolution};
use shellindent_theory::tension_field::{TensionField, TensionFieldSolution};
use std::path::{Path, PathBuf};

/// Reproduce the paper's figures 2, 3 and 4 (SVG, PNG and the CSV of every curve) and its
/// table of constants (Markdown and JSON) from the theory.
///
/// fig2: L_I/ℓ_p and L_O/ℓ_p against Δ = δR/ℓ_p²; fig3: F/(pℓ_p²) against Δ with the stiffness
/// k = F/(pRδ) in an inset; fig4: cross-sections ζ/δ against r/(δR)^{1/2} at Δ = 6.1, 15 and
/// 90.3. Simulation points, where the paper shows them, come from --sim.
#[derive(Args, Debug)]
pub struct PaperArgs {
    /// Output folder (created if missing).
    #[arg(long, default_value = "out/paper")]
    pub out: PathBuf,
    /// Simulation points to overlay: a CSV with the header `figure,label,x,y`, where figure
    /// is fig2, fig3 or fig4 and x, y are in the figure's units.
    #[arg(long, value_name = "FILE")]
    pub sim: Option<PathBuf>,
}

/// A simulation point from `--sim`.
struct SimPoint {
    figure: String,
    label: String,
    x: f64,
    y: f64,
}

fn read_sim(path: &Path) -> Result<Vec<SimPoint>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read the simulation file {}", path.display()))?;
    let mut lines = text.lines();
    let header = lines.next().unwrap_or("").trim();
    if header != "figure,label,x,y" {
        bail!(
            "{}: the first line must be the header figure,label,x,y (found {header:?})",
            path.display()
        );
    }
    let mut out = vec![];
    for (i, line) in lines.enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        let parse = |s: &str| s.parse::<f64>().ok().filter(|v| v.is_finite());
        match (f.len(), f.get(2).and_then(|s| parse(s)), f.get(3).and_then(|s| parse(s))) {
            (4, Some(x), Some(y)) if ["fig2", "fig3", "fig4"].contains(&f[0]) => out.push(SimPoint {
                figure: f[0].to_string(),
                label: f[1].to_string(),
                x,
                y,
            }),
            _ => bail!(
                "{} line {}: expected figure (fig2|fig3|fig4),label,x,y with finite numbers, found {line:?}",
                path.display(),
                i + 2
            ),
        }
    }
    Ok(out)
}

/// Add the simulation series of one figure, one marker shape per label.
fn with_sim(mut fig: Figure, sim: &[SimPoint], figure: &str) -> Figure {
    let mut labels: Vec<&str> = vec![];
    for p in sim.iter().filter(|p| p.figure == figure) {
        if !labels.contains(&p.label.as_str()) {
            labels.push(&p.label);
        }
    }
    let shapes = [
        MarkerShape::Triangle,
        MarkerShape::Square,
        MarkerShape::Circle,
        MarkerShape::Diamond,
    ];
    for (i, l) in labels.iter().enumerate() {
        let pts: Vec<(f64, f64)> = sim
            .iter()
            .filter(|p| p.figure == figure && p.label == *l)
            .map(|p| (p.x, p.y))
            .collect();
        fig = fig.with_series(Series::markers(
            format!("simulation {l}"),
            pts,
            shapes[i % 4],
        ));
    }
    fig
}

fn slug(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect::<String>()
        .split('-')
        .filter(|p| !p.is_empty())
        .collect::<Vec<_>>()
        .join("-")
}

/// Write a figure as SVG and PNG, and each of its curves as CSV.
fn write_figure(dir: &Path, name: &str, fig: &Figure, xh: &str, yh: &str) -> Result<Vec<PathBuf>> {
    fig.check()?;
    let mut written = vec![];
    let svg = dir.join(format!("{name}.svg"));
    write_svg(fig, &svg)?;
    let png = dir.join(format!("{name}.png"));
    write_png(fig, &png)?;
    written.push(svg);
    written.push(png);
    let mut all: Vec<&Series> = fig.series.iter().collect();
    if let Some(inset) = &fig.inset {
        all.extend(inset.figure.series.iter());
    }
    for s in all {
        let path = dir.join(format!("{name}_{}.csv", slug(&s.label)));
        let rows: Vec<[f64; 2]> = s
            .points
            .iter()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|&(x, y)| [x, y])
            .collect();
        write_csv(&path, &[xh, yh], rows)?;
        written.push(path);
    }
    Ok(written)
}

/// One row of the table of constants.
struct Row {
    name: &'static str,
    symbol: &'static str,
    ours: f64,
    paper: f64,
    /// The paper's printed precision: a unit in its last digit.
    unit: f64,
    printed: &'static str,
    source: &'static str,
}

pub fn run(a: PaperArgs) -> Result<()> {
    // Check everything we can before any work.
    let sim = match &a.sim {
        Some(p) => read_sim(p)?,
        None => vec![],
    };
    crate::output::prepare_folder(&a.out)?;

    let progress = Progress::new("paper", 6);
    let consts = Constants::compute();
    let membrane = MembraneShell::default();
    let onset = membrane.onset(1e-10)?;
    progress.tick(1);
    // The axisymmetric membrane shell: F and the compressive annulus.
    let axi_deltas: Vec<f64> = (0..61)
        .map(|i| 0.1 * (500.0f64).powf(i as f64 / 60.0))
        .collect();
    let axi: Vec<MembraneSolution> = membrane
        .sweep(&axi_deltas)
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?;
    progress.tick(2);
    // The tension field from just above the onset to Δ = 1000.
    let dc = onset.delta_c;
    let ft_deltas: Vec<f64> = (0..90)
        .map(|i| dc + 2e-3 * ((1000.0 - dc) / 2e-3f64).powf(i as f64 / 89.0))
        .collect();
    let ft_model = TensionField::default();
    let ft: Vec<TensionFieldSolution> = ft_model
        .sweep(&ft_deltas)
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?;
    progress.tick(3);
    let mut written = vec![];

    // Figure 2.
    let zone: Vec<(f64, (f64, f64))> = axi
        .iter()
        .filter_map(|s| s.compressive_zone().map(|z| (s.delta, z)))
        .collect();
    let fig2 = Figure::new(
        "Fig. 2: the wrinkled zone",
        Axis::log10("Δ = δR/ℓ_p^2"),
        Axis::log10("L_I/ℓ_p, L_O/ℓ_p").range(1e-2, 1e4),
    )
    .with_series(Series::line(
        "L_O, tension field",
        ft.iter().map(|s| (s.delta, s.l_outer)),
    ))
    .with_series(Series::line(
        "L_I, tension field",
        ft.iter().map(|s| (s.delta, s.l_inner)),
    ))
    .with_series(
        Series::line(
            "1.19013 Δ^{1/2} (eq. FTout)",
            ft.iter()
                .map(|s| (s.delta, consts.lambda_outer * s.delta.sqrt())),
        )
        .style(Style::Dashed),
    )
    .with_series(
        Series::line(
            "1.16923 Δ^{-1/2} (eq. FTin)",
            ft.iter()
                .map(|s| (s.delta, consts.lambda_inner / s.delta.sqrt())),
        )
        .style(Style::Dashed),
    )
    .with_series(
        Series::line(
            "σ_{θθ} < 0, axisymmetric (outer edge)",
            zone.iter().map(|(d, z)| (*d, z.1)),
        )
        .style(Style::Dotted),
    )
    .with_series(
        Series::line(
            "σ_{θθ} < 0, axisymmetric (inner edge)",
            zone.iter().map(|(d, z)| (*d, z.0)),
        )
        .style(Style::Dotted),
    );
    let fig2 = with_sim(fig2.legend(Some(Placement::TopLeft)), &sim, "fig2");
    written.extend(write_figure(
        &a.out,
        "fig2",
        &fig2,
        "delta (dR/l_p^2)",
        "L (l_p)",
    )?);
    progress.tick(4);

    // Figure 3.
    let inset = Figure::new("", Axis::log10("Δ"), Axis::linear("k = F/(pRδ)"))
        .with_series(
            Series::line(
                "k, tension field",
                ft.iter().map(|s| (s.delta, s.force / s.delta)),
            )
            .colour(Colour::palette(0)),
        )
        .with_series(
            Series::line(
                "k, axisymmetric",
                axi.iter().map(|s| (s.delta, s.force / s.delta)),
            )
            .style(Style::DashDot)
            .colour(Colour::palette(2)),
        )
        .with_series(
            Series::line(
                "k = 1.99",
                [(dc, consts.stiffness), (1000.0, consts.stiffness)],
            )
            .style(Style::Dashed)
            .colour(Colour::palette(1)),
        )
        .legend(None);
    let fig3 = Figure::new(
        "Fig. 3: force against depth",
        Axis::log10("Δ = δR/ℓ_p^2"),
        Axis::log10("F/(pℓ_p^2)"),
    )
    .with_series(Series::line(
        "tension field",
        ft.iter().map(|s| (s.delta, s.force)),
    ))
    .with_series(
        Series::line(
            "F = 1.99 Δ (eq. FTforcelaw)",
            [(1.0, consts.stiffness), (1000.0, 1000.0 * consts.stiffness)],
        )
        .style(Style::Dashed),
    )
    .with_series(
        Series::line(
            "axisymmetric membrane",
            axi.iter().map(|s| (s.delta, s.force)),
        )
        .style(Style::DashDot),
    )
    .with_series(
        Series::line(
            "mirror buckling F = πΔ",
            [
                (1.0, std::f64::consts::PI),
                (1000.0, 1000.0 * std::f64::consts::PI),
            ],
        )
        .style(Style::Dotted),
    )
    .with_marker(Marker::new(
        (dc, onset.force_c),
        format!("onset Δ_c = {dc:.2}"),
    ))
    .with_inset(Inset::new(inset).placement(Placement::BottomRight));
    let fig3 = with_sim(fig3, &sim, "fig3");
    written.extend(write_figure(
        &a.out,
        "fig3",
        &fig3,
        "delta (dR/l_p^2)",
        "F (p l_p^2)",
    )?);
    progress.tick(5);

    // Figure 4: cross-sections.
    let mut fig4 = Figure::new(
        "Fig. 4: approach to the wrinkly isometry",
        Axis::linear("r/(δR)^{1/2}").range(0.0, 1.6),
        Axis::linear("ζ/δ").range(-1.05, 0.25),
    );
    let mut prev = ft.iter().find(|s| s.delta > 6.0).cloned();
    for d in [6.1, 15.0, 90.3] {
        let s = ft_model.solve_depth(d, prev.as_ref())?;
        let pts: Vec<(f64, f64)> = (0..=320)
            .map(|k| {
                let x = 1.6 * k as f64 / 320.0;
                (x, s.mean_shape(x * d.sqrt()) / d)
            })
            .collect();
        fig4 = fig4.with_series(
            Series::line(format!("tension field, Δ = {d}"), pts).style(Style::DashDot),
        );
        prev = Some(s);
    }
    let [b1, b2, b3] = consts.shape_sqrt;
    let universal: Vec<(f64, f64)> = (0..=200)
        .map(|k| {
            let x = consts.lambda_outer * k as f64 / 200.0;
            (x, -1.0 + b1 * x + b2 * x * x - b3 * x.powi(3))
        })
        .chain([(1.6, 0.0)])
        .collect();
    let mirror: Vec<(f64, f64)> = (0..=200)
        .map(|k| {
            let x = 1.6 * k as f64 / 200.0;
            (x, if x < 1.0 { -1.0 + x * x } else { 0.0 })
        })
        .collect();
    fig4 = fig4
        .with_series(Series::line(
            "universal shape (eq. UniversalShape)",
            universal,
        ))
        .with_series(Series::line("mirror buckling", mirror).style(Style::Dotted));
    let fig4 = with_sim(fig4, &sim, "fig4");
    written.extend(write_figure(
        &a.out,
        "fig4",
        &fig4,
        "r/(dR)^(1/2)",
        "zeta/delta",
    )?);

    // The table.
    let rows = [
        Row {
            name: "outer radius of the wrinkles",
            symbol: "λ_O = L_O/(δR)^{1/2}",
            ours: consts.lambda_outer,
            paper: 1.19013,
            unit: 1e-5,
            printed: "1.19013",
            source: "eq. FTout",
        },
        Row {
            name: "stress in the annulus",
            symbol: "μ = C/(p δ^{1/2} R^{3/2})",
            ours: consts.mu,
            paper: 0.328944,
            unit: 1e-6,
            printed: "0.328944",
            source: "SI eq. mu",
        },
        Row {
            name: "stiffness",
            symbol: "F/(pRδ)",
            ours: consts.stiffness,
            paper: 1.990001,
            unit: 1e-6,
            printed: "1.990001",
            source: "SI, eq. FTforcelaw",
        },
        Row {
            name: "core constant",
            symbol: "A",
            ours: consts.core_a,
            paper: -0.696529,
            unit: 1e-6,
            printed: "-0.696529",
            source: "SI, inner tensile region",
        },
        Row {
            name: "core force factor",
            symbol: "f",
            ours: consts.core_f,
            paper: 1.81527,
            unit: 1e-5,
            printed: "1.81527",
            source: "SI, inner tensile region",
        },
        Row {
            name: "inner radius of the wrinkles",
            symbol: "λ_I = L_I (δR)^{1/2}/ℓ_p²",
            ours: consts.lambda_inner,
            paper: 1.16923,
            unit: 1e-5,
            printed: "1.16923",
            source: "eq. FTin",
        },
        Row {
            name: "universal shape, r/(δR)^{1/2}",
            symbol: "coefficient of x",
            ours: consts.shape_sqrt[0],
            paper: 0.963,
            unit: 1e-3,
            printed: "0.963",
            source: "eq. UniversalShape",
        },
        Row {
            name: "universal shape, r/(δR)^{1/2}",
            symbol: "coefficient of x²",
            ours: consts.shape_sqrt[1],
            paper: 0.5,
            unit: 0.1,
            printed: "1/2",
            source: "eq. UniversalShape",
        },
        Row {
            name: "universal shape, r/(δR)^{1/2}",
            symbol: "coefficient of −x³",
            ours: consts.shape_sqrt[2],
            paper: 0.507,
            unit: 1e-3,
            printed: "0.507",
            source: "eq. UniversalShape",
        },
        Row {
            name: "universal shape, r/L_O",
            symbol: "coefficient of ξ",
            ours: consts.shape_outer[0],
            paper: 1.146,
            unit: 1e-3,
            printed: "1.146",
            source: "SI eq. MeanShape",
        },
        Row {
            name: "universal shape, r/L_O",
            symbol: "coefficient of ξ²",
            ours: consts.shape_outer[1],
            paper: 0.708,
            unit: 1e-3,
            printed: "0.708",
            source: "SI eq. MeanShape",
        },
        Row {
            name: "universal shape, r/L_O",
            symbol: "coefficient of −ξ³",
            ours: consts.shape_outer[2],
            paper: 0.854,
            unit: 1e-3,
            printed: "0.854",
            source: "SI eq. MeanShape",
        },
        Row {
            name: "gas work, wrinkly isometry",
            symbol: "U_gas/(pRδ²)",
            ours: consts.gas_work,
            paper: 0.995,
            unit: 1e-3,
            printed: "0.995",
            source: "eq. FTUgas",
        },
        Row {
            name: "gas work, mirror buckling",
            symbol: "U_gas/(pRδ²)",
            ours: consts.gas_work_mirror,
            paper: std::f64::consts::FRAC_PI_2,
            unit: 1e-12,
            printed: "π/2",
            source: "Conclusion",
        },
        Row {
            name: "onset of wrinkling",
            symbol: "Δ_c",
            ours: onset.delta_c,
            paper: 2.52,
            unit: 1e-2,
            printed: "2.52",
            source: "main text",
        },
        Row {
            name: "onset radius",
            symbol: "r_c/ℓ_p",
            ours: onset.rho_c,
            paper: 0.58,
            unit: 1e-2,
            printed: "0.58",
            source: "main text",
        },
    ];
    let mut md = String::from(
        "# The paper's constants\n\nComputed by `shellindent paper` from their defining equations (see `shellindent-theory`'s `asymptotics` and `onset`); *agrees* means within half a unit of the last digit the paper prints.\n\n| quantity | symbol | shellindent | paper | difference | agrees | source |\n|---|---|---|---|---|---|---|\n",
    );
    let mut json_rows = vec![];
    for r in &rows {
        let diff = r.ours - r.paper;
        let agrees = diff.abs() <= 0.5 * r.unit + 1e-12;
        md.push_str(&format!(
            "| {} | {} | {:.7} | {} | {:+.2e} | {} | {} |\n",
            r.name,
            r.symbol,
            r.ours,
            r.printed,
            diff,
            if agrees { "yes" } else { "no" },
            r.source
        ));
        json_rows.push(json!({
            "quantity": r.name, "symbol": r.symbol, "shellindent": r.ours, "paper": r.printed,
            "paper_value": r.paper, "difference": diff, "agrees": agrees, "source": r.source,
        }));
    }
    md.push_str(&format!(
        "\nr_c: the paper's 0.58 is not reproduced. The minimum of the hoop stress at the onset sits at ρ_c = {:.7}, and an independent scipy computation with another formulation (bench/REFERENCE.md) gives 0.5724518122; the paper's value presumably comes from the coarser numerics of the earlier work it cites (Vella et al. 2011).\n",
        onset.rho_c
    ));
    let table_md = a.out.join("table.md");
    write_atomic(&table_md, md.as_bytes())?;
    let table_json = a.out.join("table.json");
    let doc = json!({
        "version": env!("CARGO_PKG_VERSION"),
        "constants": json_rows,
        "onset": {"delta_c": onset.delta_c, "rho_c": onset.rho_c, "force_c": onset.force_c},
    });
    write_atomic(&table_json, serde_json::to_string_pretty(&doc)?.as_bytes())?;
    written.push(table_md);
    written.push(table_json);
    progress.tick(6);
    for w in &written {
        crate::output::line(w.display())?;
    }
    Ok(())
}
