//! `shellindent stability`: the linear stability of the indented shell with bending, the
//! neutral curve Δ_n(m; τ), the onset of wrinkling Δ_c(τ) and the wrinkle number m_c(τ).

use super::{num, record};
use crate::output::{self, Format, Progress};
use anyhow::{bail, Result};
use clap::Args;
use serde_json::{Map, Value};
use shellindent_theory::stability::{self, StabilityOnset};

/// Linear stability of the axisymmetric indented shell with bending: the depth Δ_n(m; τ) at
/// which a mode cos mθ becomes neutral, the true onset of wrinkling Δ_c = min_m Δ_n and the
/// wrinkle number m_c at threshold (ours, not the paper's, which quotes only m ~ τ^{1/2}).
///
/// Depths Δ = δR/ℓ_p² (ℓ_p = (pR³/Et)^{1/2}), τ = pR²/(Et·B)^{1/2} > 4. `hoop_onset` is the
/// depth at which the hoop stress of the axisymmetric solution first vanishes (the older
/// estimate of the onset, `axisym --onset`). Method: fourth-order collocation of the mode
/// equations on a mesh graded by their local rates, a banded (O(N)) factorization and
/// inverse iteration for the eigenvalue that crosses zero, found in Δ by the secant method
/// (Δ_n to ~1e-7 relative); a range of τ continues each from the previous one. Checked
/// against a dense Chebyshev eigenvalue method and the coupled boundary-value problem in the
/// tests. About 0.12 s of CPU per τ of a range at τ ≲ 400 (0.3–0.9 s for a single τ or the
/// first of a range), 1.6 s at τ = 10⁴, 8 s at 10⁵; a range runs on --threads threads
/// (--tau 26.2:378:50 --log: 7–7.5 s of CPU in all on 2 threads; bench/stability.sh).
#[derive(Args, Debug)]
pub struct StabilityArgs {
    /// τ = pR²/(Et·B)^{1/2} (> 4): one value, or start:stop:count (see --log).
    #[arg(long, value_name = "τ | START:STOP:COUNT", allow_hyphen_values = true)]
    pub tau: String,
    /// Space a τ range geometrically.
    #[arg(long)]
    pub log: bool,
    /// Print the neutral curve Δ_n(m) at m = 2 ..= M instead (one τ only; M defaults to
    /// 2 m_c + 4).
    #[arg(long)]
    pub neutral: bool,
    /// The largest m of --neutral (≥ 2).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub m_max: Option<i64>,
    /// Threads for a τ range (default: the available cores); each takes one of N contiguous
    /// blocks of the range and continues each value from the one before it. The output keeps
    /// the order of the range.
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub threads: Option<i64>,
    #[command(flatten)]
    pub output: crate::output::FormatArgs,
}

const UNITS: &[(&str, &str)] = &[
    ("delta_c", "δR/ℓ_p²"),
    ("delta_c_continuous", "δR/ℓ_p²"),
    ("hoop_onset", "δR/ℓ_p²"),
    ("delta_n", "δR/ℓ_p²"),
];

fn taus(a: &StabilityArgs) -> Result<Vec<f64>> {
    use std::str::FromStr;
    let t = crate::ranges::Values::from_str(&a.tau)
        .map_err(|e| anyhow::anyhow!("--tau {}: {e}", a.tau))?
        .spaced(a.log, "--tau")?;
    for &v in &t {
        if !(v.is_finite() && v > 4.0 && v <= 1e6) {
            bail!("--tau = {v} is out of range: tau must lie in (4, 1e6] (at tau <= 4 the axisymmetric far field changes type)");
        }
    }
    Ok(t)
}

fn onset_record(o: &StabilityOnset) -> Map<String, Value> {
    record(vec![
        ("tau", num(o.tau)),
        ("delta_c", num(o.delta_c)),
        ("m_c", Value::from(o.m_c)),
        ("m_c_continuous", num(o.m_c_continuous)),
        ("delta_c_continuous", num(o.delta_c_continuous)),
        ("hoop_onset", num(o.hoop_onset)),
        ("eigen_solves", Value::from(o.eigen_solves)),
        ("base_solves", Value::from(o.base_solves)),
    ])
}

pub fn run(a: StabilityArgs) -> Result<()> {
    let format = a.output.format();
    let ts = taus(&a)?;
    if let Some(m) = a.m_max {
        if m < 2 {
            bail!("--m-max = {m} is out of range: m must be an integer >= 2");
        }
        if !a.neutral {
            bail!("--m-max goes with --neutral");
        }
    }
    if a.neutral && a.threads.is_some() {
        bail!("--threads goes with a --tau range, not --neutral");
    }
    if a.neutral {
        if ts.len() != 1 {
            bail!("--neutral takes one --tau, not a range");
        }
        let o = stability::onset(ts[0])?;
        let mmax = a.m_max.map(|m| m as u32).unwrap_or(2 * o.m_c + 4);
        let ms: Vec<u32> = (2..=mmax).collect();
        let progress = Progress::new("neutral curve", 1);
        // Continue outwards from m_c in both directions.
        let up: Vec<u32> = ms.iter().copied().filter(|&m| m >= o.m_c).collect();
        let down: Vec<u32> = ms.iter().rev().copied().filter(|&m| m < o.m_c).collect();
        let mut pts = stability::neutral_curve(&o, &up)?;
        pts.extend(stability::neutral_curve(&o, &down)?);
        pts.sort_by_key(|p| p.0);
        progress.tick(1);
        let records: Vec<Map<String, Value>> = pts
            .iter()
            .map(|&(m, d)| {
                record(vec![
                    ("tau", num(o.tau)),
                    ("m", Value::from(m)),
                    ("delta_n", num(d)),
                ])
            })
            .collect();
        let note = format!(
            "tau = {}: Delta_c = {:.6} at m_c = {} (hoop-stress onset {:.6})",
            o.tau, o.delta_c, o.m_c, o.hoop_onset
        );
        let format = if matches!(format, Format::Table) {
            Format::Csv
        } else {
            format
        };
        return output::print(&records, format, UNITS, Some(&note));
    }
    let threads = match a.threads {
        Some(n) if !(1..=256).contains(&n) => {
            bail!("--threads = {n} is out of range: it must be an integer in [1, 256]")
        }
        Some(n) => n as usize,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let progress = Progress::new("stability", ts.len());
    let onsets = stability::onset_sweep(&ts, threads, |done| progress.tick(done))?;
    let records: Vec<Map<String, Value>> = onsets.iter().map(onset_record).collect();
    output::print(
        &records,
        format,
        UNITS,
        Some("Delta_c, m_c: linear stability (ours); hoop_onset: first zero of the hoop stress"),
    )
}
