//! `shellindent axisym`: the axisymmetric shell, membrane (no `--tau`) or with bending.

use super::{num, record, UNITS};
use crate::output::{self, Format, Progress};
use crate::ranges;
use anyhow::{bail, Result};
use clap::Args;
use serde_json::{json, Map, Value};
use shellindent_theory::bending::{linear_stiffness, BendingShell};
use shellindent_theory::continuation::sweep_from;
use shellindent_theory::membrane::MembraneShell;
use shellindent_theory::{Model, ModelSolution};

/// The axisymmetric (unwrinkled) shell: force, hoop stress and the compressive zone.
///
/// All quantities are dimensionless as in the paper's SI: depth Δ = δR/ℓ_p², force
/// F = f/(pℓ_p²), radii ρ = r/ℓ_p, stresses in units of pR, with ℓ_p = (pR³/Et)^{1/2} and
/// τ = pR²/(Et·B)^{1/2}. Without --tau the membrane model (τ = ∞) is solved, in which the
/// hoop stress may turn compressive (the "perfectly axisymmetric" shell).
#[derive(Args, Debug)]
pub struct AxisymArgs {
    #[command(flatten)]
    pub depths: crate::ranges::DepthArgs,
    /// Find the onset of wrinkling: Δ_c where the hoop stress first vanishes, and ρ_c.
    #[arg(long, conflicts_with_all = ["delta", "sweep"])]
    pub onset: bool,
    /// Dimensionless pressure τ = pR²/(Et·B)^{1/2} (> 0): the model with bending. Without
    /// it, the membrane model (τ = ∞).
    #[arg(long, value_parser = ranges::positive_number, value_name = "τ", allow_hyphen_values = true)]
    pub tau: Option<f64>,
    /// Poisson's ratio ν, in (-1, 0.5) (enters the radial displacement only).
    #[arg(
        long,
        value_parser = ranges::poisson_ratio,
        default_value_t = 0.3,
        value_name = "ν",
        allow_hyphen_values = true
    )]
    pub nu: f64,
    /// Also write the profiles (ρ, Z, Z', Ψ, σ_rr, σ_θθ, u_r) of the last depth to FILE.csv.
    #[arg(long, value_name = "FILE.csv")]
    pub profile: Option<std::path::PathBuf>,
    #[command(flatten)]
    pub output: crate::output::FormatArgs,
}

/// The record of one depth, the same for both models.
fn record_of<S: ModelSolution>(s: &S, tau: Option<f64>, nu: f64) -> Map<String, Value> {
    let (h, r) = s.hoop_minimum();
    record(vec![
        ("delta", num(s.depth())),
        ("tau", tau.map(num).unwrap_or(Value::Null)),
        ("nu", num(nu)),
        ("force", num(s.force())),
        ("hoop_min", num(h)),
        ("rho_hoop_min", num(r)),
        (
            "compressive_zone",
            s.hoop_zone()
                .map(|(a, b)| json!([a, b]))
                .unwrap_or(Value::Null),
        ),
        ("solver", super::solver_stats(s.stats())),
    ])
}

/// Solve `model` at `deltas` by continuation, print a record per depth and write the
/// profiles of the last one.
fn solve_and_print<M: Model>(
    model: &M,
    deltas: &[f64],
    tau: Option<f64>,
    nu: f64,
    format: Format,
    profile: Option<&std::path::Path>,
    note: &str,
) -> Result<()> {
    let progress = Progress::new("axisym", deltas.len());
    let sols = sweep_from(model, deltas, None, |i, _| progress.tick(i + 1)).into_result()?;
    let records: Vec<_> = sols.iter().map(|s| record_of(s, tau, nu)).collect();
    if let (Some(path), Some(s)) = (profile, sols.last()) {
        output::write_profiles(path, &s.profiles())?;
    }
    output::print(&records, format, UNITS, Some(note))
}

pub fn run(a: AxisymArgs) -> Result<()> {
    let format = a.output.format();
    if !(a.nu > -1.0 && a.nu < 0.5) {
        bail!(
            "--nu = {} is out of range: Poisson's ratio must lie in (-1, 0.5)",
            a.nu
        );
    }
    if let Some(t) = a.tau {
        ranges::positive(t, "--tau")?;
    }
    let deltas = match (a.depths.depths()?, a.onset) {
        (Some(d), false) => d,
        (None, true) => vec![],
        _ => bail!(
            "give exactly one of --delta, --sweep or --onset (see `shellindent axisym --help`)"
        ),
    };
    if a.profile.is_some() && a.onset {
        bail!("--profile goes with --delta or --sweep, not --onset");
    }
    if let Some(tau) = a.tau {
        return bending(tau, a.nu, &deltas, a.onset, format, a.profile.as_deref());
    }
    let model = MembraneShell {
        nu: a.nu,
        ..MembraneShell::default()
    };
    if a.onset {
        let o = model.onset(1e-10)?;
        let rec = record(vec![
            ("delta_c", num(o.delta_c)),
            ("rho_c", num(o.rho_c)),
            ("force_c", num(o.force_c)),
        ]);
        return output::print(
            &[rec],
            format,
            UNITS,
            Some("membrane shell (τ = ∞); the paper: Δ_c ≈ 2.52, r_c ≈ 0.58 ℓ_p"),
        );
    }
    solve_and_print(
        &model,
        &deltas,
        None,
        a.nu,
        format,
        a.profile.as_deref(),
        "membrane shell (τ = ∞)",
    )
}

/// The model with bending (finite τ).
pub fn bending(
    tau: f64,
    nu: f64,
    deltas: &[f64],
    onset: bool,
    format: Format,
    profile: Option<&std::path::Path>,
) -> Result<()> {
    let model = BendingShell::new(tau, nu)?;
    let note = format!(
        "with bending, τ = {tau}; linear stiffness F/Δ = {:.6} (small Δ)",
        linear_stiffness(tau)
    );
    if onset {
        let o = model.with_tol(1e-8)?.onset(1e-10)?;
        let rec = record(vec![
            ("delta_c", num(o.delta_c)),
            ("rho_c", num(o.rho_c)),
            ("force_c", num(o.force_c)),
            ("tau", num(tau)),
        ]);
        return output::print(&[rec], format, UNITS, Some(&note));
    }
    solve_and_print(&model, deltas, Some(tau), nu, format, profile, &note)
}
