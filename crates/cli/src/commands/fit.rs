//! `shellindent fit`: the pressure p and stretching stiffness Et of a shell from a measured
//! force–depth curve (the model and the estimator live in `shellindent-fit`).

use super::{num, record};
use crate::output::{self, Format};
use anyhow::{bail, Context, Result};
use clap::Args;
use serde_json::{json, Map, Value};
use shellindent_fit::estimator::{check_input, fit, Fit, Setup};
use shellindent_fit::force_model::{ForceModel, Join};
use shellindent_fit::measured_curve::{read, Column, DepthUnit, ForceUnit, Layout};
use std::path::PathBuf;

/// Fit a measured force–depth curve of point indentation with the theory of the pressurized
/// shell: the linear stiffness and the axisymmetric model with bending below the onset of
/// wrinkling (with --thickness; the membrane limit without), the tension-field model above
/// it. Unknowns among the pressure p, the stretching stiffness Et and a contact-point
/// offset δ₀ (depth from contact = depth − δ₀); 95 % intervals from the profile likelihood
/// and from the covariance.
///
/// Input: a CSV (or whitespace/semicolon table) with an optional header; columns by name or
/// 1-based index; depths must increase; forces ≥ 0; '#' starts a comment line. The model
/// tables are computed once and cached (0.25 s without --thickness, 1.7 s with it, for the
/// paper's shell on this project's 2-core machine; longer when the fit wanders in τ).
#[derive(Args, Debug)]
pub struct FitArgs {
    /// The measured curve (CSV or whitespace table).
    pub data: PathBuf,
    /// The depth column: a header name or a 1-based index.
    #[arg(long, default_value = "1", value_name = "NAME|INDEX")]
    pub depth_column: String,
    /// The force column: a header name or a 1-based index.
    #[arg(long, default_value = "2", value_name = "NAME|INDEX")]
    pub force_column: String,
    /// A column of per-point force uncertainties (one standard deviation, force unit);
    /// without it the scatter is estimated from the residuals.
    #[arg(long, value_name = "NAME|INDEX")]
    pub sigma_column: Option<String>,
    /// Unit of the depths: nm, um, mm or m (required).
    #[arg(long, value_name = "UNIT")]
    pub depth_unit: Option<String>,
    /// Unit of the forces and uncertainties: pN, nN, uN, mN or N (required).
    #[arg(long, value_name = "UNIT")]
    pub force_unit: Option<String>,
    /// Shell radius R (m), required.
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub radius: Option<f64>,
    /// Poisson's ratio ν, in (-1, 0.5).
    #[arg(
        long,
        default_value_t = 0.3,
        value_name = "ν",
        allow_hyphen_values = true
    )]
    pub poisson: f64,
    /// Shell thickness t (m), if known: the model with bending (τ = pR²√(12(1−ν²))/(Et·t)),
    /// and E = Et/t reported. Without it, the membrane limit τ = ∞.
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub thickness: Option<f64>,
    /// The unknowns, comma separated, among p, Et, offset.
    #[arg(long, default_value = "p,Et", value_name = "LIST")]
    pub fit: String,
    /// Pressure p (Pa): held if p is not fitted, else the start.
    #[arg(long, value_name = "PA", allow_hyphen_values = true)]
    pub pressure: Option<f64>,
    /// Stretching stiffness Et (N/m): held if Et is not fitted, else the start.
    #[arg(
        long,
        value_name = "N/M",
        allow_hyphen_values = true,
        conflicts_with = "young"
    )]
    pub stretching: Option<f64>,
    /// Young's modulus E (Pa), with --thickness: sets Et = E t (held or start).
    #[arg(long, value_name = "PA", allow_hyphen_values = true)]
    pub young: Option<f64>,
    /// Contact-point offset δ₀ (m): held if offset is not fitted, else the start.
    #[arg(
        long,
        default_value_t = 0.0,
        value_name = "M",
        allow_hyphen_values = true
    )]
    pub offset: f64,
    /// How the tension-field branch meets the axisymmetric one at the onset: continuous
    /// (its force shifted by the bending correction there) or switch (as `shellindent curve`).
    #[arg(long, default_value = "continuous", value_parser = ["continuous", "switch"])]
    pub join: String,
    /// The depth Δ = δR/ℓ_p² where the tension-field branch takes over (default: the membrane
    /// onset 2.5196; up to 4.4): the axisymmetric shell with bending persists past it until
    /// its linear-stability onset. With --thickness only.
    #[arg(
        long,
        value_name = "Δ",
        allow_hyphen_values = true,
        requires = "thickness"
    )]
    pub onset_delta: Option<f64>,
    /// Folder of the cached model tables (default: $SHELLINDENT_CACHE, else
    /// $XDG_CACHE_HOME/shellindent, else ~/.cache/shellindent).
    #[arg(long, value_name = "DIR")]
    pub cache_dir: Option<PathBuf>,
    /// Keep the model tables in memory only.
    #[arg(long, conflicts_with = "cache_dir")]
    pub no_cache: bool,
    /// Also draw data, fit, the onset and the residuals into FILE.svg or FILE.png.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Print the data, the fit, the residuals and the regime per point as CSV.
    #[arg(long, conflicts_with = "json")]
    pub csv: bool,
    /// Print everything as JSON.
    #[arg(long)]
    pub json: bool,
}

fn positive(name: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        bail!("{name} = {v} must be a finite number > 0")
    }
}

pub fn run(a: FitArgs) -> Result<()> {
    let depth_unit = match &a.depth_unit {
        Some(u) => DepthUnit::parse(u).map_err(anyhow::Error::msg)?,
        None => bail!(
            "--depth-unit is required (nm, um, mm or m): the depths in the file carry no unit"
        ),
    };
    let force_unit = match &a.force_unit {
        Some(u) => ForceUnit::parse(u).map_err(anyhow::Error::msg)?,
        None => bail!(
            "--force-unit is required (pN, nN, uN, mN or N): the forces in the file carry no unit"
        ),
    };
    let radius = positive(
        "--radius",
        a.radius
            .ok_or_else(|| anyhow::anyhow!("--radius is required (the shell radius R in m)"))?,
    )?;
    if !(a.poisson > -1.0 && a.poisson < 0.5) {
        bail!("--poisson = {} must lie in (-1, 0.5)", a.poisson);
    }
    let thickness = a
        .thickness
        .map(|t| positive("--thickness", t))
        .transpose()?;
    if let Some(t) = thickness {
        if t >= radius {
            bail!("--thickness = {t} m must be < the radius R = {radius} m (a thin shell)");
        }
    }
    if !a.offset.is_finite() {
        bail!("--offset = {} must be a finite number", a.offset);
    }
    let (mut fp, mut fy, mut fo) = (false, false, false);
    for item in a.fit.split(',').map(str::trim) {
        match item {
            "p" => fp = true,
            "Et" | "E" => fy = true,
            "offset" => fo = true,
            _ => bail!("--fit: `{item}` is not one of p, Et, offset"),
        }
    }
    let pressure = a.pressure.map(|p| positive("--pressure", p)).transpose()?;
    let stretching = match (a.stretching, a.young) {
        (Some(y), _) => Some(positive("--stretching", y)?),
        (None, Some(e)) => {
            let e = positive("--young", e)?;
            let t =
                thickness.ok_or_else(|| anyhow::anyhow!("--young needs --thickness (Et = E t)"))?;
            Some(e * t)
        }
        _ => None,
    };
    if !fp && pressure.is_none() {
        bail!("p is not fitted: give its value with --pressure");
    }
    if !fy && stretching.is_none() {
        bail!("Et is not fitted: give its value with --stretching (or --young with --thickness)");
    }
    if let Some(p) = &a.plot {
        match p.extension().and_then(|e| e.to_str()) {
            Some("svg") | Some("png") => {}
            _ => bail!(
                "--plot {}: the file name must end in .svg or .png",
                p.display()
            ),
        }
        let dir = p
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .map(PathBuf::from)
            .unwrap_or_else(|| ".".into());
        if !dir.is_dir() {
            bail!(
                "--plot {}: the folder {} does not exist",
                p.display(),
                dir.display()
            );
        }
    }
    let layout = Layout {
        depth: Column::parse(&a.depth_column),
        force: Column::parse(&a.force_column),
        sigma: a.sigma_column.as_deref().map(Column::parse),
        depth_unit,
        force_unit,
    };
    let text = std::fs::read_to_string(&a.data)
        .with_context(|| format!("cannot read {}", a.data.display()))?;
    let source = a.data.display().to_string();
    let curve = read(&text, &layout, &source).map_err(anyhow::Error::msg)?;
    let setup = Setup {
        radius,
        poisson: a.poisson,
        thickness,
        fit_pressure: fp,
        fit_stretching: fy,
        fit_offset: fo,
        pressure,
        stretching,
        offset: a.offset,
    };
    check_input(&curve, &setup)?;
    let cache = if a.no_cache {
        None
    } else {
        a.cache_dir
            .clone()
            .or_else(shellindent_fit::force_model::default_cache_dir)
    };
    let join = if a.join == "switch" {
        Join::Switch
    } else {
        Join::Continuous
    };
    if let Some(dir) = &cache {
        let fresh = !dir.is_dir();
        if fresh {
            eprintln!(
                "fit: tabulating the model force curve once (seconds; more with --thickness); cached in {}",
                dir.display()
            );
        }
    }
    let mut model = ForceModel::new(join, cache)?;
    if let Some(d) = a.onset_delta {
        model = model.with_join_depth(d)?;
    }
    let f = fit(&curve, &setup, &model)?;
    if let Some(p) = &a.plot {
        plot(&f, p)?;
    }
    let format = Format::from_flags(a.json, a.csv);
    print(&f, &a, format)
}

/// Data (markers), fit (line), the onset of wrinkling (dashed) and, in an inset, the
/// residuals against depth.
fn plot(f: &Fit, path: &std::path::Path) -> Result<()> {
    use shellindent_figure::{
        write_png, write_svg, Axis, Figure, Inset, MarkerShape, Placement, Series, Style,
    };
    let data: Vec<(f64, f64)> = f.points.iter().map(|q| (q.depth, q.force)).collect();
    let model: Vec<(f64, f64)> = f.points.iter().map(|q| (q.depth, q.model)).collect();
    let fmax = f
        .points
        .iter()
        .fold(0.0f64, |m, q| m.max(q.force.max(q.model)));
    let (dmin, dmax) = (f.points[0].depth, f.points[f.points.len() - 1].depth);
    let onset = f.onset_depth + f.offset;
    let residuals = Figure::new(
        "",
        Axis::linear("depth δ").unit("m"),
        Axis::linear("residual").unit("N"),
    )
    .with_series(Series::markers(
        "residual",
        f.points.iter().map(|q| (q.depth, q.residual)),
        MarkerShape::Circle,
    ))
    .with_series(Series::line("", [(dmin, 0.0), (dmax, 0.0)]).style(Style::Dotted))
    .legend(None);
    let mut fig = Figure::new(
        "Force curve fit",
        Axis::linear("depth δ").unit("m"),
        Axis::linear("force f").unit("N"),
    )
    .with_series(Series::markers("data", data, MarkerShape::Circle))
    .with_series(Series::line("fit", model));
    if onset > dmin && onset < dmax {
        fig = fig.with_series(
            Series::line("onset of wrinkling", [(onset, 0.0), (onset, fmax)]).style(Style::Dashed),
        );
    }
    let fig = fig.with_inset(Inset::new(residuals).placement(Placement::BottomRight));
    let written = if path.extension().is_some_and(|e| e == "png") {
        write_png(&fig, path)
    } else {
        write_svg(&fig, path)
    };
    written.with_context(|| format!("cannot write the plot {}", path.display()))
}

const POINT_UNITS: &[(&str, &str)] = &[
    ("depth", "m"),
    ("force", "N"),
    ("model", "N"),
    ("residual", "N"),
    ("normalized_residual", "σ"),
    ("delta", "δR/ℓ_p²"),
];

fn point_records(f: &Fit) -> Vec<Map<String, Value>> {
    f.points
        .iter()
        .map(|p| {
            record(vec![
                ("depth", num(p.depth)),
                ("force", num(p.force)),
                ("model", num(p.model)),
                ("residual", num(p.residual)),
                ("normalized_residual", num(p.normalized_residual)),
                ("delta", num(p.delta)),
                ("regime", json!(p.regime)),
            ])
        })
        .collect()
}

fn print(f: &Fit, a: &FitArgs, format: Format) -> Result<()> {
    match format {
        Format::Json => {
            let doc = json!({
                "data": a.data.display().to_string(),
                "radius": a.radius, "poisson": a.poisson, "thickness": a.thickness,
                "join": a.join,
                "fit": f,
            });
            output::line(serde_json::to_string_pretty(&doc)?)
        }
        Format::Csv => {
            output::print(&point_records(f), Format::Csv, POINT_UNITS, None)?;
            for w in &f.warnings {
                eprintln!("warning: {w}");
            }
            Ok(())
        }
        Format::Table => {
            let rows: Vec<Map<String, Value>> = f
                .estimates
                .iter()
                .map(|e| {
                    let (plo, phi) = e
                        .profile_interval
                        .as_ref()
                        .map(|i| (num(i.lo), num(i.hi)))
                        .unwrap_or((Value::Null, Value::Null));
                    record(vec![
                        ("unknown", json!(e.name)),
                        ("unit", json!(e.unit)),
                        ("value", num(e.value)),
                        ("std_error", num(e.standard_error)),
                        ("profile_lo", plo),
                        ("profile_hi", phi),
                        ("covariance_lo", num(e.covariance_interval.lo)),
                        ("covariance_hi", num(e.covariance_interval.hi)),
                    ])
                })
                .collect();
            let mut counts: Vec<(&str, usize)> = vec![];
            for p in &f.points {
                match counts.iter_mut().find(|(r, _)| *r == p.regime) {
                    Some(c) => c.1 += 1,
                    None => counts.push((p.regime, 1)),
                }
            }
            let mut note = format!(
                "p = {} Pa, Et = {} N/m{}{}; ℓ_p = {:.6e} m{}; onset of wrinkling δ_c = {:.6e} m; \
                 χ² = {:.6e}, {} degrees of freedom, {}; points per regime: {}; \
                 model interpolation error ≤ {:.1e} (relative); {} iterations\n",
                output::significant(f.pressure, 7),
                output::significant(f.stretching, 7),
                f.young
                    .map(|e| format!(", E = {} Pa", output::significant(e, 7)))
                    .unwrap_or_default(),
                if a.fit.contains("offset") {
                    format!(", δ₀ = {:.6e} m", f.offset)
                } else {
                    String::new()
                },
                f.l_p,
                f.tau
                    .map(|t| format!(", τ = {t:.4}"))
                    .unwrap_or_else(|| ", τ = ∞ (membrane limit: no --thickness)".into()),
                f.onset_depth,
                f.chi2,
                f.dof,
                if f.sigma_given {
                    format!("reduced χ² = {:.4} (uncertainties given)", f.reduced_chi2)
                } else {
                    format!(
                        "no uncertainties given: residual scatter s = {:.4e} N",
                        f.residual_scatter
                    )
                },
                counts
                    .iter()
                    .map(|(r, c)| format!("{r} {c}"))
                    .collect::<Vec<_>>()
                    .join(", "),
                f.interpolation_error,
                f.iterations,
            );
            for w in &f.warnings {
                note.push_str(&format!("warning: {w}\n"));
            }
            output::print(&rows, Format::Table, &[], Some(&note))
        }
    }
}
