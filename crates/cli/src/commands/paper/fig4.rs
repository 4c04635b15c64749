//! Figure 4 of the paper: cross-sections ζ/δ against r/(δR)^{1/2} of the tension field at
//! Δ = 6.1, 15 and 90.3, approaching the universal shape of eq. UniversalShape, with the
//! mirror-buckled shape for comparison.

use super::overlay::{with_sim, SimPoint};
use super::Theory;
use anyhow::Result;
use shellindent_figure::{Axis, Figure, Series, Style};
use shellindent_theory::Model;

/// The figure, with the simulation points of `fig4`. Solves the three depths, continuing
/// from the sweep's first solution above Δ = 6.
pub fn figure(t: &Theory, sim: &[SimPoint]) -> Result<Figure> {
    let (ft, ft_model, consts) = (&t.ft, &t.ft_model, &t.consts);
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
    Ok(with_sim(fig4, sim, "fig4"))
}
