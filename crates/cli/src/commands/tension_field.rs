//! `shellindent ft`: the wrinkled shell in tension-field theory.

use super::{num, record, UNITS};
use crate::output::{self, Progress};
use anyhow::{bail, Result};
use clap::Args;
use serde_json::{Map, Value};
use shellindent_theory::continuation::sweep_from;
use shellindent_theory::tension_field::{TensionField, TensionFieldSolution};
use shellindent_theory::ModelSolution;

/// The wrinkled shell (tension-field theory, τ = ∞): the wrinkled annulus L_I < ρ < L_O,
/// the force and C (Ψ = C in the annulus, σ_rr = C/ρ).
///
/// Dimensionless as in the paper's SI: Δ = δR/ℓ_p², F = f/(pℓ_p²), L_I, L_O in ℓ_p, C in
/// pRℓ_p. Only depths above the onset of wrinkling Δ_c ≈ 2.52 are wrinkled.
#[derive(Args, Debug)]
pub struct FtArgs {
    #[command(flatten)]
    pub depths: crate::ranges::DepthArgs,
    /// Also write the profiles (ρ, Z (the mean shape), Z', Ψ, σ_rr, σ_θθ, u_r for ν = 0.3)
    /// of the last depth to FILE.csv.
    #[arg(long, value_name = "FILE.csv")]
    pub profile: Option<std::path::PathBuf>,
    #[command(flatten)]
    pub output: crate::output::FormatArgs,
}

pub fn ft_record(s: &TensionFieldSolution) -> Map<String, Value> {
    record(vec![
        ("delta", num(s.delta)),
        ("l_inner", num(s.l_inner)),
        ("l_outer", num(s.l_outer)),
        ("force", num(s.force)),
        ("c", num(s.c)),
        ("solver", super::solver_stats(&s.bvp.stats)),
    ])
}

pub fn run(a: FtArgs) -> Result<()> {
    let format = a.output.format();
    let Some(deltas) = a.depths.depths()? else {
        bail!("give exactly one of --delta or --sweep (see `shellindent ft --help`)");
    };
    let dc = shellindent_theory::tension_field::onset_depth()?;
    if let Some(d) = deltas.iter().find(|&&d| d <= dc) {
        bail!(
            "the shell is not wrinkled at Δ = {d}: the hoop stress stays tensile up to Δ_c = {dc:.6}; use `shellindent axisym --delta {d}` there"
        );
    }
    let model = TensionField::default();
    let progress = Progress::new("ft", deltas.len());
    let sols = sweep_from(&model, &deltas, None, |i, _| progress.tick(i + 1)).into_result()?;
    let records: Vec<_> = sols.iter().map(ft_record).collect();
    if let (Some(path), Some(s)) = (&a.profile, sols.last()) {
        output::write_profiles(path, &s.profiles())?;
    }
    output::print(
        &records,
        format,
        UNITS,
        Some("tension-field theory (τ = ∞)"),
    )
}
