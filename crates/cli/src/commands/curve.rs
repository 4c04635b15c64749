//! `shellindent curve`: the force curve of a physical shell, in SI units.

use super::{num, record};
use crate::output::{self, Format, Progress};
use crate::ranges;
use anyhow::{bail, Context, Result};
use clap::Args;
use serde_json::{json, Map, Value};
use shellindent_figure::{write_png, write_svg, Axis, Figure, Marker, Series, Style};
use shellindent_theory::curve::{force_curve_with_onset_to, OnsetCriterion};
use shellindent_theory::{Scales, Shell};
use std::path::PathBuf;

/// The force on a point indenter against depth for a physical shell (SI units in and out),
/// with the regime at each depth, the onset of wrinkling, the wrinkled zone and the
/// predicted number of wrinkles.
///
/// Regimes (decided by `shellindent_theory::curve`): "linear" (F within 1% of the linear
/// pressurized stiffness with bending), "axisymmetric" (below the onset of wrinkling, the
/// model with bending), "wrinkled" (tension-field theory; "wrinkled (onset)" past the onset
/// with bending but below the membrane's, solved with bending), "isometry" (wrinkled, F
/// within 1% of 1.99 pRδ). Defaults: the paper's aluminium sphere.
#[derive(Args, Debug)]
pub struct CurveArgs {
    /// Young's modulus E (Pa).
    #[arg(
        long,
        value_parser = ranges::positive_number,
        default_value_t = 70e9,
        value_name = "PA",
        allow_hyphen_values = true
    )]
    pub young: f64,
    /// Shell thickness t (m).
    #[arg(
        long,
        value_parser = ranges::positive_number,
        default_value_t = 0.3e-3,
        value_name = "M",
        allow_hyphen_values = true
    )]
    pub thickness: f64,
    /// Shell radius R (m).
    #[arg(
        long,
        value_parser = ranges::positive_number,
        default_value_t = 1.0,
        value_name = "M",
        allow_hyphen_values = true
    )]
    pub radius: f64,
    /// Poisson's ratio ν, in (-1, 0.5).
    #[arg(
        long,
        value_parser = ranges::poisson_ratio,
        default_value_t = 0.3,
        value_name = "ν",
        allow_hyphen_values = true
    )]
    pub poisson: f64,
    /// Internal pressure p (Pa).
    #[arg(
        long,
        value_parser = ranges::positive_number,
        default_value_t = 0.1e6,
        value_name = "PA",
        allow_hyphen_values = true
    )]
    pub pressure: f64,
    /// Indentation depth(s) δ in metres: one value 0.01, an increasing list 0.01,0.02 or a
    /// range start:stop:count (linear spacing; see --log).
    #[arg(
        long,
        default_value = "0.001:0.1:50",
        value_name = "δ|δ,δ,...|START:STOP:COUNT",
        allow_hyphen_values = true
    )]
    pub depth: ranges::Values,
    /// Space a range of depths geometrically.
    #[arg(long)]
    pub log: bool,
    /// Take the onset of wrinkling from the linear stability of the shell with bending
    /// (`shellindent stability`: Δ_c and m_c, ~1 s more) where it lies above the hoop-stress
    /// onset (the default, the first zero of the hoop stress).
    #[arg(long)]
    pub stability_onset: bool,
    /// Also draw the curve into FILE.svg or FILE.png.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub accuracy: super::ToleranceArgs,
    #[command(flatten)]
    pub output: crate::output::FormatArgs,
}

const UNITS: &[(&str, &str)] = &[
    ("depth", "m"),
    ("delta", "δR/ℓ_p²"),
    ("force", "N"),
    ("stiffness", "N/m"),
    ("l_inner", "m"),
    ("l_outer", "m"),
];

pub fn run(a: CurveArgs) -> Result<()> {
    let format = a.output.format();
    let tol = a.accuracy.tol()?;
    let scales = Scales::new(Shell {
        young: a.young,
        thickness: a.thickness,
        radius: a.radius,
        poisson: a.poisson,
        pressure: a.pressure,
    })?;
    let depths = a.depth.spaced(a.log, "--depth")?;
    if let Some(w) = depths.windows(2).find(|w| w[0] >= w[1]) {
        bail!(
            "--depth: the depths of a curve must increase, but {} is followed by {}",
            w[0],
            w[1]
        );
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
    let tau = scales.tau;
    let progress = Progress::new("curve", depths.len());
    let curve = force_curve_with_onset_to(&scales, &depths, tol, a.stability_onset, |done| {
        progress.tick(done)
    })?;
    let criterion = match curve.onset.criterion {
        OnsetCriterion::HoopStress if a.stability_onset => {
            "hoop stress (the linear-stability onset lies below it)".to_string()
        }
        OnsetCriterion::HoopStress => "hoop stress".to_string(),
        OnsetCriterion::LinearStability { m } => format!("linear stability, m_c = {m}"),
    };
    let (k_lin, delta_c) = (curve.linear_stiffness, curve.onset.delta_c);
    let warnings = curve.warnings.clone();
    let records: Vec<Map<String, Value>> = curve
        .points
        .iter()
        .zip(&depths)
        .map(|(p, &depth)| {
            let f_si = scales.force_to_si(p.force);
            record(vec![
                ("depth", num(depth)),
                ("delta", num(p.delta)),
                ("force", num(f_si)),
                ("stiffness", num(f_si / depth)),
                ("regime", json!(p.label())),
                (
                    "l_inner",
                    p.l_inner
                        .map(|v| num(scales.radius_to_si(v)))
                        .unwrap_or(Value::Null),
                ),
                (
                    "l_outer",
                    p.l_outer
                        .map(|v| num(scales.radius_to_si(v)))
                        .unwrap_or(Value::Null),
                ),
                (
                    "wrinkle_number",
                    p.wrinkle_number
                        .map(|v| num(v.round()))
                        .unwrap_or(Value::Null),
                ),
            ])
        })
        .collect();
    let onset_si = scales.depth_to_si(delta_c);
    let summary = format!(
        "shell: E = {} Pa, t = {} m, R = {} m, ν = {}, p = {} Pa; ℓ_p = {:.6e} m, τ = {:.4}; \
         linear stiffness {:.6e} N/m = {:.6} pR; onset of wrinkling ({criterion}) δ_c = {:.6e} m (Δ_c = {:.5}); \
         wrinkled stiffness → 1.99 pR = {:.6e} N/m",
        a.young,
        a.thickness,
        a.radius,
        a.poisson,
        a.pressure,
        scales.l_p,
        tau,
        scales.stiffness_to_si(k_lin),
        k_lin,
        onset_si,
        delta_c,
        scales.stiffness_to_si(curve.wrinkled_stiffness),
    );
    if let Some(p) = &a.plot {
        // Both branches meet at the onset.
        let f_on = scales.force_to_si(curve.onset.force_c);
        let line = |wrinkled: bool| -> Vec<(f64, f64)> {
            let mut v: Vec<(f64, f64)> = curve
                .points
                .iter()
                .zip(&depths)
                .filter(|(p, _)| p.regime.is_wrinkled() == wrinkled)
                .map(|(p, &x)| (x, scales.force_to_si(p.force)))
                .collect();
            if !v.is_empty() && onset_si > depths[0] && onset_si < depths[depths.len() - 1] {
                v.push((onset_si, f_on));
                v.sort_by(|a, b| a.0.total_cmp(&b.0));
            }
            v
        };
        let dmin = depths[0];
        let dmax = depths[depths.len() - 1];
        let fig = Figure::new(
            "Indentation force",
            Axis::linear("depth δ").unit("m"),
            Axis::linear("force f").unit("N"),
        )
        .with_series(Series::line("unwrinkled (with bending)", line(false)))
        .with_series(Series::line("wrinkled (tension field)", line(true)))
        .with_series(
            Series::line(
                "linear stiffness",
                [
                    (dmin, scales.stiffness_to_si(k_lin) * dmin),
                    (dmax, scales.stiffness_to_si(k_lin) * dmax),
                ],
            )
            .style(Style::Dotted),
        )
        .with_series(
            Series::line(
                "f = 1.99 pRδ",
                [
                    (
                        dmin,
                        scales.stiffness_to_si(curve.wrinkled_stiffness) * dmin,
                    ),
                    (
                        dmax,
                        scales.stiffness_to_si(curve.wrinkled_stiffness) * dmax,
                    ),
                ],
            )
            .style(Style::Dashed),
        );
        let fig = if onset_si > dmin && onset_si < dmax {
            fig.with_marker(Marker::new((onset_si, f_on), "onset of wrinkling"))
        } else {
            fig
        };
        let written = if p.extension().is_some_and(|e| e == "png") {
            write_png(&fig, p)
        } else {
            write_svg(&fig, p)
        };
        written.with_context(|| format!("cannot write the plot {}", p.display()))?;
    }
    match format {
        Format::Json => {
            let doc = json!({
                "shell": {"young": a.young, "thickness": a.thickness, "radius": a.radius, "poisson": a.poisson, "pressure": a.pressure},
                "scales": {"l_p": scales.l_p, "tau": tau, "stretching": scales.stretching, "bending": scales.bending},
                "linear_stiffness": scales.stiffness_to_si(k_lin),
                "onset_depth": onset_si,
                "onset_delta": delta_c,
                "onset_criterion": curve.onset.criterion,
                "warnings": warnings,
                "points": records,
            });
            crate::output::line(serde_json::to_string_pretty(&doc)?)?;
            Ok(())
        }
        _ => {
            let mut note = summary;
            for w in &warnings {
                note.push_str(&format!("\nwarning: {w}"));
            }
            output::print(
                &records,
                format,
                UNITS,
                if format == Format::Table {
                    Some(&note)
                } else {
                    None
                },
            )?;
            if format == Format::Csv {
                for w in &warnings {
                    eprintln!("warning: {w}");
                }
            }
            Ok(())
        }
    }
}
