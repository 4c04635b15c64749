//! Figure 2 of the paper: the wrinkled zone L_I < r < L_O against the depth Δ, with the
//! large-Δ laws of eqs. FTout and FTin and the compressive zone of the axisymmetric shell.

use super::overlay::{with_sim, SimPoint};
use super::Theory;
use shellindent_figure::{Axis, Figure, Placement, Series, Style};

/// The figure, with the simulation points of `fig2`.
pub fn figure(t: &Theory, sim: &[SimPoint]) -> Figure {
    let (ft, axi, consts) = (&t.ft, &t.axi, &t.consts);
    let zone: Vec<(f64, (f64, f64))> = axi
        .iter()
        .filter_map(|s| s.compressive_zone().map(|z| (s.delta, z)))
        .collect();
    let fig2 = Figure::new(
        "Fig. 2: the wrinkled zone",
        Axis::log10(if sim.iter().any(|p| p.figure == "fig2" && !p.in_legend) {
            "Δ = δR/ℓ_p^2 (simulation: coloured A ≥ 0.1 max A, grey σ_{θθ} < 0)"
        } else {
            "Δ = δR/ℓ_p^2"
        }),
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
    with_sim(fig2.legend(Some(Placement::TopLeft)), sim, "fig2")
}
