//! Figure 4 of the paper: cross-sections ζ/δ against r/(δR)^{1/2} of the tension field at
//! Δ = 6.1, 15 and 90.3, approaching the universal shape of eq. UniversalShape, with the
//! mirror-buckled shape for comparison. Where simulation sections are drawn at r < 0 (the
//! trough, as the paper draws it; the crest at r > 0) the axis covers both signs and the
//! axisymmetric theory's curves are mirrored.

use super::overlay::{with_sim, SimPoint};
use super::Theory;
use anyhow::Result;
use shellindent_figure::{Axis, Figure, Series, Style};
use shellindent_theory::Model;

/// The figure, with the simulation points of `fig4`. Solves the three depths, continuing
/// from the sweep's first solution above Δ = 6.
pub fn figure(t: &Theory, sim: &[SimPoint]) -> Result<Figure> {
    let (ft, ft_model, consts) = (&t.ft, &t.ft_model, &t.consts);
    let both = sim.iter().any(|p| p.figure == "fig4" && p.x < 0.0);
    let x_min = if both { -1.6 } else { 0.0 };
    // an axisymmetric curve given for r ≥ 0, drawn over the axis (mirrored when r < 0 shows)
    let sym = |pts: Vec<(f64, f64)>| -> Vec<(f64, f64)> {
        if !both {
            return pts;
        }
        let left = pts
            .iter()
            .rev()
            .filter(|p| p.0 > 0.0)
            .map(|&(x, y)| (-x, y));
        left.chain(pts.iter().copied()).collect()
    };
    let x_label = if both {
        "r/(δR)^{1/2} (simulation: trough r < 0, crest r > 0)"
    } else {
        "r/(δR)^{1/2}"
    };
    let mut fig4 = Figure::new(
        "Fig. 4: approach to the wrinkly isometry",
        Axis::linear(x_label).range(x_min, 1.6),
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
            Series::line(format!("tension field, Δ = {d}"), sym(pts)).style(Style::DashDot),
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
            sym(universal),
        ))
        .with_series(Series::line("mirror buckling", sym(mirror)).style(Style::Dotted));
    Ok(with_sim(fig4, sim, "fig4"))
}
