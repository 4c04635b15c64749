//! `shellindent wrinkles`: energies of the wrinkled shell and the predicted wrinkle number.

use super::{num, record, UNITS};
use crate::output;
use crate::ranges;
use anyhow::{bail, Result};
use clap::Args;
use shellindent_theory::continuation::sweep;
use shellindent_theory::energies::energies;
use shellindent_theory::tension_field::{TensionField, TensionFieldSolution};

/// Energies of the wrinkled shell at depth Δ and the wrinkle number m* that minimises the
/// sub-dominant (stretching + bending) energy of the wrinkles (main text eq. (17), the scaling of m).
///
/// Energies in units of pℓ_p⁴/R (= pRδ² at Δ = 1).
#[derive(Args, Debug)]
pub struct WrinklesArgs {
    /// Depth(s) Δ = δR/ℓ_p² (> Δ_c ≈ 2.52): one value 15, a list 10,20 or a range
    /// start:stop:count (see --log).
    #[arg(
        long,
        value_name = "Δ|Δ,Δ,...|START:STOP:COUNT",
        allow_hyphen_values = true
    )]
    pub delta: ranges::Values,
    /// Space a range of depths geometrically.
    #[arg(long)]
    pub log: bool,
    /// Dimensionless pressure τ = pR²/(Et·B)^{1/2} (> 0); the paper's shell has 52.5.
    #[arg(
        long,
        value_parser = ranges::positive_number,
        default_value_t = 52.5,
        value_name = "τ",
        allow_hyphen_values = true
    )]
    pub tau: f64,
    /// Poisson's ratio ν, in (-1, 0.5).
    #[arg(
        long,
        value_parser = ranges::poisson_ratio,
        default_value_t = 0.3,
        value_name = "ν",
        allow_hyphen_values = true
    )]
    pub nu: f64,
    #[command(flatten)]
    pub output: crate::output::FormatArgs,
}

pub fn run(a: WrinklesArgs) -> Result<()> {
    let deltas = a.delta.spaced(a.log, "--delta")?;
    ranges::positive(a.tau, "--tau")?;
    if !(a.nu > -1.0 && a.nu < 0.5) {
        bail!(
            "--nu = {} is out of range: Poisson's ratio must lie in (-1, 0.5)",
            a.nu
        );
    }
    let dc = shellindent_theory::tension_field::onset_depth()?;
    if let Some(d) = deltas.iter().find(|&&d| d <= dc) {
        bail!(
            "the shell is not wrinkled at Δ = {d}: the hoop stress stays tensile up to Δ_c = {dc:.6}; use `shellindent axisym --delta {d}` there"
        );
    }
    let sols = sweep(&TensionField::default(), &deltas).into_result()?;
    let records = sols
        .iter()
        .zip(&deltas)
        .map(|(s, &delta)| record_of(s, delta, &a))
        .collect::<Result<Vec<_>>>()?;
    output::print(
        &records,
        a.output.format(),
        UNITS,
        Some(
            "energies in units of pℓ_p⁴/R; m* minimises U_s + U_b (SI \"The sub-dominant energy\")",
        ),
    )
}

/// The energies and the wrinkle number of the solution `s` at depth `delta`.
fn record_of(
    s: &TensionFieldSolution,
    delta: f64,
    a: &WrinklesArgs,
) -> Result<serde_json::Map<String, serde_json::Value>> {
    let e = energies(s, a.tau, a.nu)?;
    Ok(record(vec![
        ("delta", num(delta)),
        ("tau", num(a.tau)),
        ("nu", num(a.nu)),
        ("force", num(s.force)),
        ("l_inner", num(s.l_inner)),
        ("l_outer", num(s.l_outer)),
        ("gas_work", num(e.gas)),
        ("gas_work_over_delta2", num(e.gas_over_delta_squared)),
        ("strain", num(e.strain)),
        ("strain_annulus", num(e.strain_annulus)),
        ("stretch_wrinkles", num(e.stretch_at_optimum)),
        ("bend_wrinkles", num(e.bend_at_optimum)),
        ("wrinkle_number", num(e.wrinkle_number)),
        ("wrinkle_number_rounded", num(e.wrinkle_number.round())),
        ("scaling_prefactor", num(e.scaling_prefactor)),
    ]))
}
