//! Figure 3 of the paper: the force F/(pℓ_p²) against the depth Δ (tension field,
//! axisymmetric membrane, F = 1.99 Δ of eq. FTforcelaw and mirror buckling F = πΔ), the onset
//! of wrinkling marked, and the stiffness k = F/(pRδ) in an inset.

use super::overlay::{with_sim, SimPoint};
use super::Theory;
use shellindent_figure::{Axis, Colour, Figure, Inset, Marker, Placement, Series, Style};

/// The figure, with the simulation points of `fig3`.
pub fn figure(t: &Theory, sim: &[SimPoint]) -> Figure {
    let (ft, axi, consts, onset) = (&t.ft, &t.axi, &t.consts, &t.onset);
    let dc = onset.delta_c;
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
    with_sim(fig3, sim, "fig3")
}
