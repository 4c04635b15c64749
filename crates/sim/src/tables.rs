//! The measurement tables of a run (`shellindent simulate`, and the Python package's
//! `simulate(out=…)`): `wrinkles.csv` (one row per converged load step, SI and
//! dimensionless: [`wrinkle_rows`], [`wrinkles_csv`]) and, per step, `profile_NNNN.csv` (per
//! ring: mean deflection, envelope, crest and trough sections, averaged hoop stress) and
//! `spectrum_NNNN.csv` (per ring: the azimuthal amplitudes a_m). All are rewritten from the
//! checkpoint's steps, so a resumed run never duplicates or drops a row. The measurements
//! themselves are [`crate::wrinkles`]'.

use crate::config::SimConfig;
use crate::model::ShellModel;
use crate::run::{InflatedReference, StepResult};
use crate::stability::Onset;
use crate::wrinkles::measure;
use shellindent_files::write_atomic;
use shellindent_theory::Scales;
use std::fmt::Write as _;
use std::io;
use std::path::Path;

/// Modes written per ring in `spectrum_NNNN.csv`.
const SPECTRUM_M: usize = 60;

/// The theory's scales of the configured shell (None without pressure).
pub fn scales(cfg: &SimConfig) -> Option<Scales> {
    cfg.shell.scales().ok()
}

fn num(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.9e}")
    } else {
        String::new()
    }
}

fn opt(v: Option<f64>) -> String {
    v.map(num).unwrap_or_default()
}

/// Header of `wrinkles.csv`.
pub const WRINKLES_HEADER: &[&str] = &[
    "step",
    "depth (m)",
    "Delta",
    "force (N)",
    "F",
    "m",
    "m power fraction",
    "amplitude (m)",
    "amplitude/t",
    "r of largest amplitude (m)",
    "L_I envelope (m)",
    "L_O envelope (m)",
    "L_I hoop (m)",
    "L_O hoop (m)",
    "L_I envelope/l_p",
    "L_O envelope/l_p",
    "L_I hoop/l_p",
    "L_O hoop/l_p",
    "stretching energy (J)",
    "bending energy (J)",
    "gas work (J)",
    "stretching energy/(p l_p^4/R)",
    "bending energy/(p l_p^4/R)",
    "gas work/(p l_p^4/R)",
    "lowest eigenvalue (Pa/m)",
    "lowest mode m",
    "stable",
    "switched branch",
    "step end",
];

/// One row of `wrinkles.csv`: the measurements of a converged load step, SI units, with
/// the scales that make them dimensionless (None where the shell has no pressure).
#[derive(Clone, Debug, PartialEq)]
pub struct WrinkleRow {
    pub step: usize,
    /// Depth δ \[m\] and Δ = δR/ℓ_p².
    pub depth: f64,
    pub delta: Option<f64>,
    /// Force f \[N\] and F = f/(pℓ_p²).
    pub force: f64,
    pub force_dimensionless: Option<f64>,
    /// Dominant azimuthal number of the deflection (None: axisymmetric) and the fraction of
    /// the non-axisymmetric power in it.
    pub m: Option<usize>,
    pub m_fraction: f64,
    /// Largest azimuthal envelope A \[m\], A/t, and its radius \[m\].
    pub amplitude: f64,
    pub amplitude_over_thickness: f64,
    pub amplitude_radius: f64,
    /// Wrinkled zone (L_I, L_O) \[m\] from the envelope: None before the onset of the run,
    /// where the envelope is the ring mesh's imprint on an axisymmetric state.
    pub zone_envelope: Option<(f64, f64)>,
    /// Compressive zone (L_I, L_O) \[m\] of the averaged hoop stress.
    pub zone_hoop: Option<(f64, f64)>,
    /// ℓ_p = (pR³/Et)^{1/2} \[m\].
    pub l_p: Option<f64>,
    /// Stretching and bending energies and the gas work p(V_infl − V) \[J\].
    pub stretching: f64,
    pub bending: f64,
    pub gas: f64,
    /// The energy unit pℓ_p⁴/R \[J\].
    pub energy_unit: Option<f64>,
    /// Lowest Hessian eigenvalue \[Pa/m\] and the azimuthal number of its mode (stability
    /// tracking only).
    pub lowest_eigenvalue: Option<f64>,
    pub lowest_mode_m: Option<usize>,
    /// The unshifted Hessian positive definite at the state.
    pub stable: bool,
    /// Reached by switching branch along the lowest mode.
    pub switched: bool,
    /// The state at the load step's target depth (false: a converged sub-step of a halved
    /// or adapted increment, which carries the same step number; `profile_NNNN.csv` is the
    /// step end's).
    pub step_end: bool,
}

/// Whether the state at `depth` is wrinkled: the run found an onset and `depth` is at or
/// beyond the first depth off the axisymmetric branch.
pub fn wrinkled_at(onset: Option<&Onset>, depth: f64) -> bool {
    onset.is_some_and(|o| depth >= o.beyond_depth)
}

/// The rows of `wrinkles.csv`: one per step that carries measurements.
pub fn wrinkle_rows(
    cfg: &SimConfig,
    steps: &[StepResult],
    onset: Option<&Onset>,
) -> Vec<WrinkleRow> {
    let sc = scales(cfg);
    let t = cfg.shell.thickness;
    steps
        .iter()
        .enumerate()
        .filter_map(|(i, s)| {
            let me = s.measures.as_ref()?;
            let wrinkled = wrinkled_at(onset, s.depth);
            Some(WrinkleRow {
                step: s.step,
                depth: s.depth,
                delta: sc.map(|c| c.depth_to_dimensionless(s.depth)),
                force: s.force,
                force_dimensionless: sc.map(|c| c.force_to_dimensionless(s.force)),
                m: me.m,
                m_fraction: me.m_fraction,
                amplitude: me.amplitude,
                amplitude_over_thickness: me.amplitude / t,
                amplitude_radius: me.amplitude_radius,
                zone_envelope: me.zone_envelope.filter(|_| wrinkled),
                zone_hoop: me.zone_hoop,
                l_p: sc.map(|c| c.l_p),
                stretching: me.stretching,
                bending: me.bending,
                gas: me.gas,
                energy_unit: sc.map(|c| c.energy_to_si(1.0)),
                lowest_eigenvalue: s.stability.as_ref().map(|st| st.lowest()),
                lowest_mode_m: s.stability.as_ref().and_then(|st| st.mode_m),
                stable: s.stats.stable,
                switched: s.switched,
                step_end: steps.get(i + 1).is_none_or(|n| n.step != s.step),
            })
        })
        .collect()
}

/// The text of `wrinkles.csv` (header [`WRINKLES_HEADER`]; numbers `{:.9e}`, empty where
/// there is none).
pub fn wrinkles_csv(rows: &[WrinkleRow]) -> String {
    let mut out = WRINKLES_HEADER.join(",");
    out.push('\n');
    let dimless = |v: Option<f64>, u: Option<f64>| match (v, u) {
        (Some(v), Some(u)) => num(v / u),
        _ => String::new(),
    };
    let int = |m: Option<usize>| m.map(|m| m.to_string()).unwrap_or_default();
    for r in rows {
        let (env, hoop) = (r.zone_envelope, r.zone_hoop);
        let row = [
            r.step.to_string(),
            num(r.depth),
            opt(r.delta),
            num(r.force),
            opt(r.force_dimensionless),
            int(r.m),
            num(r.m_fraction),
            num(r.amplitude),
            num(r.amplitude_over_thickness),
            num(r.amplitude_radius),
            opt(env.map(|z| z.0)),
            opt(env.map(|z| z.1)),
            opt(hoop.map(|z| z.0)),
            opt(hoop.map(|z| z.1)),
            dimless(env.map(|z| z.0), r.l_p),
            dimless(env.map(|z| z.1), r.l_p),
            dimless(hoop.map(|z| z.0), r.l_p),
            dimless(hoop.map(|z| z.1), r.l_p),
            num(r.stretching),
            num(r.bending),
            num(r.gas),
            dimless(Some(r.stretching), r.energy_unit),
            dimless(Some(r.bending), r.energy_unit),
            dimless(Some(r.gas), r.energy_unit),
            opt(r.lowest_eigenvalue),
            int(r.lowest_mode_m),
            r.stable.to_string(),
            r.switched.to_string(),
            r.step_end.to_string(),
        ];
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

/// `force.csv` from the steps of a run (atomically): step, depth, force and the two
/// elastic energies in SI units.
pub fn write_force(path: &Path, steps: &[StepResult]) -> io::Result<()> {
    let rows = steps.iter().map(|s| {
        [
            s.step as f64,
            s.depth,
            s.force,
            s.membrane_energy,
            s.bending_energy,
        ]
    });
    shellindent_files::write_csv(
        path,
        &[
            "step",
            "depth (m)",
            "force (N)",
            "membrane energy (J)",
            "bending energy (J)",
        ],
        rows,
    )
}

/// `wrinkles.csv` from the steps of a run (atomically), with the onset of the run `onset`.
pub fn write_wrinkles(
    path: &Path,
    cfg: &SimConfig,
    steps: &[StepResult],
    onset: Option<&Onset>,
) -> io::Result<()> {
    write_atomic(
        path,
        wrinkles_csv(&wrinkle_rows(cfg, steps, onset)).as_bytes(),
    )
}

/// `profile_NNNN.csv` and `spectrum_NNNN.csv` of one state.
pub fn write_profiles(
    dir: &Path,
    cfg: &SimConfig,
    model: &ShellModel,
    x: &[f64],
    step: &StepResult,
    inflated_volume: f64,
) -> io::Result<()> {
    let tag = format!("{:04}", step.step);
    write_profiles_tagged(dir, cfg, model, x, step.depth, inflated_volume, &tag)
}

/// `profile_TAG.csv` and `spectrum_TAG.csv` of a state at `depth` \[m\] (also an iterate
/// that is no equilibrium: a solve cut by `max_iter`, [`crate::run::Progress::Cut`]).
pub fn write_profiles_tagged(
    dir: &Path,
    cfg: &SimConfig,
    model: &ShellModel,
    x: &[f64],
    depth: f64,
    inflated_volume: f64,
    tag: &str,
) -> io::Result<()> {
    let reference = InflatedReference::new(cfg, inflated_volume);
    let (_, profile) = measure(model, x, reference.strain, reference.lift, inflated_volume);
    let sc = scales(cfg);
    let pr = cfg.shell.pressure * cfg.shell.radius;
    let mut p = String::from(
        "r (m),rho,mean deflection (m),envelope (m),crest zeta/delta,trough zeta/delta,crest deflection (m),trough deflection (m),hoop stress (N/m),hoop stress/(pR)\n",
    );
    let mut sp = String::from("r (m),m,amplitude (m)\n");
    for r in &profile {
        let over = |v: f64| {
            if depth > 0.0 {
                num(v / depth)
            } else {
                String::new()
            }
        };
        let _ = writeln!(
            p,
            "{},{},{},{},{},{},{},{},{},{}",
            num(r.r),
            opt(sc.map(|c| r.r / c.l_p)),
            num(r.mean),
            num(r.envelope),
            over(r.crest),
            over(r.trough),
            num(r.crest),
            num(r.trough),
            num(r.hoop),
            if pr > 0.0 {
                num(r.hoop / pr)
            } else {
                String::new()
            },
        );
        for (m, a) in r.spectrum.iter().enumerate().skip(1).take(SPECTRUM_M) {
            let _ = writeln!(sp, "{},{m},{}", num(r.r), num(*a));
        }
    }
    write_atomic(dir.join(format!("profile_{tag}.csv")), p.as_bytes())?;
    write_atomic(dir.join(format!("spectrum_{tag}.csv")), sp.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::{NewtonStats, NewtonStatus};
    use crate::wrinkles::Measures;

    fn state(step: usize, depth: f64) -> StepResult {
        StepResult {
            step,
            depth,
            force: 1.0,
            membrane_energy: 0.0,
            bending_energy: 0.0,
            volume: 0.0,
            stats: NewtonStats {
                status: NewtonStatus::Converged,
                iterations: 3,
                residual: 1e-10,
                shifts: 0,
                factorizations: 3,
                stable: true,
                cg_iterations: 0,
                causes: Default::default(),
                pin_force: 0.0,
                stable_only_pinned: false,
                energy_change: 0.0,
                start_residual: 0.0,
            },
            solves: 1,
            stability: None,
            wrinkle_m: None,
            wrinkle_amplitude: 0.0,
            switched: false,
            measures: Some(Measures {
                m: None,
                m_fraction: 0.0,
                amplitude: 0.0,
                amplitude_radius: 0.0,
                zone_envelope: None,
                zone_hoop: None,
                stretching: 0.0,
                bending: 0.0,
                gas: 0.0,
            }),
        }
    }

    /// A step reached in three sub-steps (a halved increment) gives three rows with its
    /// number, the last marked as the step's end; the column is the last of the header.
    #[test]
    fn sub_steps_share_the_step_number_and_the_end_is_marked() {
        let steps = [
            state(0, 0.0),
            state(1, 1e-3),
            state(2, 1.5e-3),
            state(2, 1.75e-3),
            state(2, 2e-3),
        ];
        let rows = wrinkle_rows(&SimConfig::default(), &steps, None);
        let ends: Vec<(usize, bool)> = rows.iter().map(|r| (r.step, r.step_end)).collect();
        assert_eq!(
            ends,
            [(0, true), (1, true), (2, false), (2, false), (2, true)]
        );
        let csv = wrinkles_csv(&rows);
        let mut lines = csv.lines();
        assert!(lines.next().is_some_and(|h| h.ends_with(",step end")));
        assert!(lines.nth(2).is_some_and(|l| l.ends_with(",false")));
    }
}
