//! Our figure (not the paper's): the neutral curves Δ_n(m) of the linear stability of the
//! indented shell with bending ([`shellindent_theory::stability`]) at the paper's values of
//! τ = 26.2, 52.5, 177 and 378, with the onset (Δ_c, m_c) of each marked, and the hoop-stress
//! onset of each τ (drawn at its m_c) and the membrane onset Δ* for comparison.

use anyhow::Result;
use shellindent_figure::{Axis, Figure, MarkerShape, Series, Style};
use shellindent_theory::stability::{self, StabilityOnset};

/// The τ values of the figure (those of the paper's simulations).
pub const TAUS: [f64; 4] = [26.2, 52.5, 177.0, 378.0];

/// The integers m of the curve at an onset: from 2 (or m_c/3) to 2.5 m_c, at most ~30 of them.
fn wavenumbers(o: &StabilityOnset) -> Vec<u32> {
    let lo = (o.m_c / 3).max(2);
    let hi = (5 * o.m_c / 2).max(lo + 4);
    let step = ((hi - lo) / 30).max(1);
    (lo..=hi).step_by(step as usize).collect()
}

/// The onset at one τ and its neutral curve (m, Δ_n).
pub type NeutralCurve = (StabilityOnset, Vec<(u32, f64)>);

/// The onsets and neutral curves at [`TAUS`], each τ continued from the previous.
pub fn curves() -> Result<Vec<NeutralCurve>> {
    let mut out: Vec<NeutralCurve> = vec![];
    for tau in TAUS {
        let o = stability::onset_from(tau, out.last().map(|p| &p.0))?;
        let ms = wavenumbers(&o);
        // Continue outwards from m_c in both directions.
        let up: Vec<u32> = ms.iter().copied().filter(|&m| m >= o.m_c).collect();
        let down: Vec<u32> = ms.iter().rev().copied().filter(|&m| m < o.m_c).collect();
        let mut pts = stability::neutral_curve(&o, &up)?;
        pts.extend(stability::neutral_curve(&o, &down)?);
        pts.sort_by_key(|p| p.0);
        out.push((o, pts));
    }
    Ok(out)
}

/// The figure from [`curves`].
pub fn figure(curves: &[NeutralCurve]) -> Figure {
    let dmax = curves
        .iter()
        .flat_map(|c| c.1.iter().map(|p| p.1))
        .fold(0.0f64, f64::max);
    let mmax = curves
        .iter()
        .flat_map(|c| c.1.iter().map(|p| p.0 as f64))
        .fold(2.0f64, f64::max);
    let mut fig = Figure::new(
        "Neutral curves of the indented shell with bending (ours, not in the paper)",
        Axis::log10("wrinkle number m").range(2.0, mmax * 1.1),
        Axis::linear("Δ = δR/ℓ_p²").range(2.0, dmax.min(12.0)),
    );
    for (o, pts) in curves {
        let line: Vec<(f64, f64)> = pts.iter().map(|&(m, d)| (m as f64, d)).collect();
        fig = fig.with_series(Series::line(format!("Δ_n(m), τ = {}", o.tau), line));
    }
    let onsets: Vec<(f64, f64)> = curves
        .iter()
        .map(|c| (c.0.m_c_continuous, c.0.delta_c_continuous))
        .collect();
    fig = fig.with_series(Series::markers(
        "onset (m_c, Δ_c), continuous m",
        onsets,
        MarkerShape::Circle,
    ));
    let hoop: Vec<(f64, f64)> = curves
        .iter()
        .map(|c| (c.0.m_c_continuous, c.0.hoop_onset))
        .collect();
    fig = fig.with_series(Series::markers(
        "hoop-stress onset of each τ (at its m_c)",
        hoop,
        MarkerShape::Square,
    ));
    fig.with_series(
        Series::line(
            "membrane onset Δ* = 2.5196",
            [(2.0, 2.5196073), (mmax * 1.1, 2.5196073)],
        )
        .style(Style::Dashed),
    )
}
