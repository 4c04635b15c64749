//! `shellindent axisym`: the axisymmetric shell, membrane (no `--tau`) or with bending.

use super::{check_max_depth, num, record, UNITS};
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
/// hoop stress may turn compressive (the "perfectly axisymmetric" shell); it accepts
/// 0 < Δ ≤ 10⁴, through mirror buckling (F/Δ → π). The shallow-shell equations hold for
/// δ ≪ R, i.e. Δ ≪ Et/(pR) (about 200 for the paper's shells: `shellindent curve` warns).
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
    pub accuracy: super::ToleranceArgs,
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
    let tol = a.accuracy.tol()?;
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
    if let Some(tau) = a.tau.filter(|&t| t <= BENDING_REACH) {
        return bending(
            tau,
            a.nu,
            tol,
            &deltas,
            a.onset,
            format,
            a.profile.as_deref(),
        );
    }
    check_max_depth(
        &deltas,
        shellindent_theory::model::MEMBRANE_MAX_DEPTH,
        "the membrane model",
    )?;
    let model = MembraneShell {
        nu: a.nu,
        tol,
        ..MembraneShell::default()
    };
    if let Some(tau) = a.tau {
        // τ beyond the reach of the bending solver: bending is neglected, and the note
        // says by how much that changes F; where that would be more than 1 % (τΔ < 260,
        // towards the linear regime where bending sets the stiffness) the depth is refused.
        if let Some(d) = deltas
            .iter()
            .find(|&&d| bending_correction(tau, d) > MAX_NEGLECTED_BENDING)
        {
            bail!(
                "Δ = {d} with τ = {tau:e} is out of range: bending changes F there by about 2.6/(τΔ) = {:.1e} (> 1 %) and the bending solver reaches τ ≤ {BENDING_REACH:e}; accepted: Δ ≥ {:.3e} (τΔ ≥ 260)",
                bending_correction(tau, *d),
                2.6 / (MAX_NEGLECTED_BENDING * tau)
            );
        }
        let note = bending_neglected(tau, &deltas);
        eprintln!("axisym: {note}");
        if a.onset {
            bail!("--onset with --tau {tau}: {note}; use `axisym --onset` (the membrane onset) instead");
        }
        return solve_and_print(
            &model,
            &deltas,
            Some(tau),
            a.nu,
            format,
            a.profile.as_deref(),
            &note,
        );
    }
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

/// The largest τ the model with bending is solved at. Its continuation in τ (from the
/// membrane-like state) fails beyond about τ = 2.4·10⁴ at Δ = 4 (measured: τ = 10⁴
/// converges, 10⁶ fails at τ = 24 300 with a singular Jacobian); above this reach the
/// membrane model is used instead, see [`bending_neglected`].
pub const BENDING_REACH: f64 = 1e4;

/// The largest relative change of F by bending that the membrane model may neglect in its
/// place (beyond [`BENDING_REACH`]): 1 %, where τΔ = 260 and the estimate
/// [`bending_correction`] still holds (measured down to τΔ = 500).
pub const MAX_NEGLECTED_BENDING: f64 = 1e-2;

/// The relative change of F by bending, `≈ 2.6/(τΔ)` for τΔ ≫ 1: measured as
/// (F_bending − F_membrane)/F_membrane = 5.0e-3 at τ = 10⁴, Δ = 0.05 (τΔ·ε = 2.5) and
/// 6.6e-5 at τ = 10⁴, Δ = 4 (2.6), and 4.4e-2 … 1.4e-3 for τ = 100 … 3000 at Δ = 4
/// (τε ≈ 0.67, i.e. τΔε ≈ 2.7). Below τΔ ~ 1 bending sets the linear stiffness
/// F/Δ = π s/artanh s and the membrane is wrong.
pub fn bending_correction(tau: f64, delta: f64) -> f64 {
    2.6 / (tau * delta)
}

/// The note of a membrane solve standing in for the model with bending at τ.
fn bending_neglected(tau: f64, deltas: &[f64]) -> String {
    let dmin = deltas.iter().copied().fold(f64::INFINITY, f64::min);
    format!(
        "τ = {tau:e} is beyond the reach of the bending solver (τ ≤ {BENDING_REACH:e}): solved with the membrane model (τ = ∞); bending would change F by about 2.6/(τΔ) relative, ≤ {:.1e} at these depths",
        bending_correction(tau, dmin)
    )
}

/// The model with bending (finite τ).
pub fn bending(
    tau: f64,
    nu: f64,
    tol: f64,
    deltas: &[f64],
    onset: bool,
    format: Format,
    profile: Option<&std::path::Path>,
) -> Result<()> {
    let model = BendingShell::new(tau, nu)?.with_tol(tol)?;
    let note = format!(
        "with bending, τ = {tau}; linear stiffness F/Δ = {:.6} (small Δ)",
        linear_stiffness(tau)
    );
    if onset {
        // The onset is searched on solutions at least as accurate as 1e-8 (Δ_c to 1e-10).
        let o = model.with_tol(tol.min(1e-8))?.onset(1e-10)?;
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
