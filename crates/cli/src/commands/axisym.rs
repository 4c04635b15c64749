//! `shellindent axisym`: the axisymmetric shell, membrane (no `--tau`) or with bending.

use super::{num, record, UNITS};
use crate::output::{self, Format, Progress};
use crate::ranges;
use anyhow::{bail, Result};
use clap::Args;
use serde_json::{json, Map, Value};
use shellindent_theory::bending::{linear_stiffness, BendingShell, BendingSolution};
use shellindent_theory::membrane::{MembraneShell, MembraneSolution};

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

fn membrane_record(s: &MembraneSolution, nu: f64) -> Map<String, Value> {
    let (h, r) = s.hoop_minimum();
    record(vec![
        ("delta", num(s.delta)),
        ("tau", Value::Null),
        ("nu", num(nu)),
        ("force", num(s.force)),
        ("hoop_min", num(h)),
        ("rho_hoop_min", num(r)),
        (
            "compressive_zone",
            s.compressive_zone()
                .map(|(a, b)| json!([a, b]))
                .unwrap_or(Value::Null),
        ),
        ("solver", super::solver_stats(&s.bvp.stats)),
    ])
}

pub fn run(a: AxisymArgs) -> Result<()> {
    let format = a.output.format();
    if !(a.nu > -1.0 && a.nu < 0.5) || !a.nu.is_finite() {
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
    let model = MembraneShell::default();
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
    let progress = Progress::new("axisym", deltas.len());
    let mut records = vec![];
    let mut last: Option<MembraneSolution> = None;
    for (i, &d) in deltas.iter().enumerate() {
        let s = model.solve_depth(d, last.as_ref())?;
        records.push(membrane_record(&s, a.nu));
        last = Some(s);
        progress.tick(i + 1);
    }
    if let (Some(path), Some(s)) = (&a.profile, &last) {
        output::write_profiles(path, &s.profiles(a.nu))?;
    }
    output::print(&records, format, UNITS, Some("membrane shell (τ = ∞)"))
}

/// The annulus where σ_θθ < 0 in a solution of the model with bending, from its mesh
/// (ends refined by bisection on the interpolant).
pub fn bending_zone(s: &BendingSolution) -> Option<(f64, f64)> {
    if s.min_hoop_stress >= 0.0 {
        return None;
    }
    let hoop = |r: f64| s.eval(r)[3];
    let i = s.sigma_tt.iter().position(|&v| v < 0.0)?;
    let j = s.sigma_tt.iter().rposition(|&v| v < 0.0)?;
    let root = |mut pos: f64, mut neg: f64| {
        for _ in 0..100 {
            let mid = 0.5 * (pos + neg);
            if hoop(mid) < 0.0 {
                neg = mid;
            } else {
                pos = mid;
            }
        }
        0.5 * (pos + neg)
    };
    let lo = if i > 0 {
        root(s.rho[i - 1], s.rho[i])
    } else {
        s.rho[0]
    };
    let hi = if j + 1 < s.rho.len() {
        root(s.rho[j + 1], s.rho[j])
    } else {
        s.rho[j]
    };
    Some((lo, hi))
}

fn bending_record(s: &BendingSolution) -> Map<String, Value> {
    record(vec![
        ("delta", num(s.delta)),
        ("tau", num(s.tau)),
        ("nu", num(s.nu)),
        ("force", num(s.force)),
        ("hoop_min", num(s.min_hoop_stress)),
        ("rho_hoop_min", num(s.min_hoop_at)),
        (
            "compressive_zone",
            bending_zone(s)
                .map(|(a, b)| json!([a, b]))
                .unwrap_or(Value::Null),
        ),
    ])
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
        let s = model.compression_onset(1e-8)?;
        let rec = record(vec![
            ("delta_c", num(s.delta)),
            ("rho_c", num(s.min_hoop_at)),
            ("force_c", num(s.force)),
            ("tau", num(tau)),
        ]);
        return output::print(&[rec], format, UNITS, Some(&note));
    }
    let progress = Progress::new("axisym", deltas.len());
    let mut records = vec![];
    let mut last: Option<BendingSolution> = None;
    for (i, &d) in deltas.iter().enumerate() {
        let s = model.solve_depth(d, last.as_ref(), 1e-6)?;
        records.push(bending_record(&s));
        last = Some(s);
        progress.tick(i + 1);
    }
    if let (Some(path), Some(s)) = (profile, &last) {
        let p = shellindent_theory::membrane::Profiles {
            rho: s.rho.clone(),
            z: s.z.clone(),
            slope: s.slope.clone(),
            psi: s.psi.clone(),
            sigma_rr: s.sigma_rr.clone(),
            sigma_qq: s.sigma_tt.clone(),
            u_r: s.u_r.clone(),
        };
        output::write_profiles(path, &p)?;
    }
    output::print(&records, format, UNITS, Some(&note))
}
