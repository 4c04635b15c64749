//! `shellindent curve`: the force curve of a physical shell, in SI units.

use super::{num, record};
use crate::output::{self, Format, Progress};
use crate::ranges;
use anyhow::{bail, Context, Result};
use clap::Args;
use serde_json::{json, Map, Value};
use shellindent_figure::{write_png, write_svg, Axis, Figure, Marker, Series, Style};
use shellindent_theory::asymptotics::Constants;
use shellindent_theory::bending::{linear_stiffness, BendingShell, BendingSolution};
use shellindent_theory::energies::energies;
use shellindent_theory::tension_field::{onset_depth, TensionField, TensionFieldSolution};
use shellindent_theory::{Scales, Shell};
use std::path::PathBuf;

/// The force on a point indenter against depth for a physical shell (SI units in and out),
/// with the regime at each depth, the onset of wrinkling, the wrinkled zone and the
/// predicted number of wrinkles.
///
/// Regimes: "linear" (F within 1% of the linear pressurized stiffness with bending),
/// "axisymmetric" (below the onset of wrinkling, the model with bending), "wrinkled"
/// (tension-field theory), "isometry" (wrinkled, F within 1% of 1.99 pRδ). Defaults: the
/// paper's aluminium sphere.
#[derive(Args, Debug)]
pub struct CurveArgs {
    /// Young's modulus E (Pa).
    #[arg(
        long,
        default_value_t = 70e9,
        value_name = "PA",
        allow_hyphen_values = true
    )]
    pub young: f64,
    /// Shell thickness t (m).
    #[arg(
        long,
        default_value_t = 0.3e-3,
        value_name = "M",
        allow_hyphen_values = true
    )]
    pub thickness: f64,
    /// Shell radius R (m).
    #[arg(
        long,
        default_value_t = 1.0,
        value_name = "M",
        allow_hyphen_values = true
    )]
    pub radius: f64,
    /// Poisson's ratio ν, in (-1, 0.5).
    #[arg(
        long,
        default_value_t = 0.3,
        value_name = "ν",
        allow_hyphen_values = true
    )]
    pub poisson: f64,
    /// Internal pressure p (Pa).
    #[arg(
        long,
        default_value_t = 0.1e6,
        value_name = "PA",
        allow_hyphen_values = true
    )]
    pub pressure: f64,
    /// Indentation depths start:stop:count in metres (linear spacing; see --log).
    #[arg(
        long,
        default_value = "0.001:0.1:50",
        value_name = "START:STOP:COUNT",
        allow_hyphen_values = true
    )]
    pub depth: String,
    /// Space the depths geometrically.
    #[arg(long)]
    pub log: bool,
    /// Also draw the curve into FILE.svg or FILE.png.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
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
    let scales = Scales::new(Shell {
        young: a.young,
        thickness: a.thickness,
        radius: a.radius,
        poisson: a.poisson,
        pressure: a.pressure,
    })?;
    let depths = ranges::range(&a.depth, "--depth", a.log)?;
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
    let nu = a.poisson;
    let consts = Constants::compute();
    let k_lin = linear_stiffness(tau);
    let bending = BendingShell::new(tau, nu)?;
    let onset = bending.compression_onset(1e-8)?;
    let delta_c_membrane = onset_depth()?;
    // The shell wrinkles where the hoop stress of the axisymmetric shell turns compressive;
    // tension-field theory (τ = ∞) describes it beyond its own onset.
    let delta_c = onset.delta;
    let mut warnings: Vec<String> = vec![];
    if tau < 10.0 {
        warnings.push(format!(
            "τ = {tau:.3} is not ≫ 1: bending matters, and tension-field theory (τ = ∞) is only indicative"
        ));
    }
    let d_max = scales.depth_to_dimensionless(depths[depths.len() - 1]);
    if tau * tau < 700.0 && d_max > 0.01 * (tau * tau).exp() {
        warnings.push(format!(
            "Δ up to {d_max:.3e} is not ≪ exp(τ²) = {:.3e}: the wrinkle energy is not negligible (main text eq. 19)",
            (tau * tau).exp()
        ));
    }
    if depths[depths.len() - 1] > 0.1 * a.radius {
        warnings.push(format!(
            "depths up to {} m are not ≪ R = {} m: the shallow-shell equations assume δ ≪ R",
            depths[depths.len() - 1],
            a.radius
        ));
    }
    let progress = Progress::new("curve", depths.len());
    let ft_model = TensionField::default();
    let mut last_b: Option<BendingSolution> = None;
    let mut last_ft: Option<TensionFieldSolution> = None;
    let mut records: Vec<Map<String, Value>> = vec![];
    let mut points = vec![];
    for (i, &depth) in depths.iter().enumerate() {
        let d = scales.depth_to_dimensionless(depth);
        let (force, regime, li, lo, m) = if d > delta_c && d > delta_c_membrane {
            let s = ft_model.solve_depth(d, last_ft.as_ref())?;
            let e = energies(&s, tau, nu)?;
            let regime = if (s.force / (consts.stiffness * d) - 1.0).abs() < 0.01 {
                "isometry"
            } else {
                "wrinkled"
            };
            let r = (
                s.force,
                regime,
                Some(s.l_inner),
                Some(s.l_outer),
                Some(e.wrinkle_number),
            );
            last_ft = Some(s);
            r
        } else {
            let s = bending.solve_depth(d, last_b.as_ref(), 1e-6)?;
            let regime = if (s.force / (k_lin * d) - 1.0).abs() < 0.01 {
                "linear"
            } else if d > delta_c {
                "wrinkled (onset)"
            } else {
                "axisymmetric"
            };
            let r = (s.force, regime, None, None, None);
            last_b = Some(s);
            r
        };
        let f_si = scales.force_to_si(force);
        points.push((depth, f_si, regime));
        records.push(record(vec![
            ("depth", num(depth)),
            ("delta", num(d)),
            ("force", num(f_si)),
            ("stiffness", num(f_si / depth)),
            ("regime", json!(regime)),
            (
                "l_inner",
                li.map(|v| num(scales.radius_to_si(v)))
                    .unwrap_or(Value::Null),
            ),
            (
                "l_outer",
                lo.map(|v| num(scales.radius_to_si(v)))
                    .unwrap_or(Value::Null),
            ),
            (
                "wrinkle_number",
                m.map(|v| num(v.round())).unwrap_or(Value::Null),
            ),
        ]));
        progress.tick(i + 1);
    }
    let onset_si = scales.depth_to_si(delta_c);
    let summary = format!(
        "shell: E = {} Pa, t = {} m, R = {} m, ν = {}, p = {} Pa; ℓ_p = {:.6e} m, τ = {:.4}; \
         linear stiffness {:.6e} N/m = {:.6} pR; onset of wrinkling δ_c = {:.6e} m (Δ_c = {:.5}); \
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
        scales.stiffness_to_si(consts.stiffness),
    );
    if let Some(p) = &a.plot {
        // Both branches meet at the onset.
        let f_on = scales.force_to_si(onset.force);
        let line = |pred: &dyn Fn(&str) -> bool| -> Vec<(f64, f64)> {
            let mut v: Vec<(f64, f64)> = points
                .iter()
                .filter(|(_, _, r)| pred(r))
                .map(|&(x, y, _)| (x, y))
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
        .with_series(Series::line(
            "unwrinkled (with bending)",
            line(&|r| !r.starts_with("wrinkled") && r != "isometry"),
        ))
        .with_series(Series::line(
            "wrinkled (tension field)",
            line(&|r| r.starts_with("wrinkled") || r == "isometry"),
        ))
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
                    (dmin, scales.stiffness_to_si(consts.stiffness) * dmin),
                    (dmax, scales.stiffness_to_si(consts.stiffness) * dmax),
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
