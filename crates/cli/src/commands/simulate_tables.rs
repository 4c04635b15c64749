//! The measurement tables of `shellindent simulate`: `wrinkles.csv` (one row per converged
//! load step, SI and dimensionless) and, per step, `profile_NNNN.csv` (per ring: mean
//! deflection, envelope, crest and trough sections, averaged hoop stress) and
//! `spectrum_NNNN.csv` (per ring: the azimuthal amplitudes a_m). All are rewritten from the
//! checkpoint's steps, so a resumed run never duplicates or drops a row.

use anyhow::Result;
use shellindent_files::write_atomic;
use shellindent_sim::config::SimConfig;
use shellindent_sim::model::ShellModel;
use shellindent_sim::run::{InflatedReference, StepResult};
use shellindent_sim::stability::Onset;
use shellindent_sim::wrinkles::measure;
use shellindent_theory::{Scales, Shell};
use std::fmt::Write as _;
use std::path::Path;

/// Modes written per ring in `spectrum_NNNN.csv`.
const SPECTRUM_M: usize = 60;

/// The theory's scales of the configured shell (None without pressure).
pub fn scales(cfg: &SimConfig) -> Option<Scales> {
    let s = &cfg.shell;
    Scales::new(Shell {
        young: s.young,
        thickness: s.thickness,
        radius: s.radius,
        poisson: s.poisson,
        pressure: s.pressure,
    })
    .ok()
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
];

/// `wrinkles.csv` from the steps of a run. The envelope's zone is left empty before the
/// onset (`onset`): there the envelope is the ring mesh's imprint on an axisymmetric state.
pub fn write_wrinkles(
    path: &Path,
    cfg: &SimConfig,
    steps: &[StepResult],
    onset: Option<&Onset>,
) -> Result<()> {
    let sc = scales(cfg);
    let t = cfg.shell.thickness;
    let mut out = WRINKLES_HEADER.join(",");
    out.push('\n');
    for s in steps {
        let Some(me) = &s.measures else { continue };
        let wrinkled = onset.is_some_and(|o| s.depth >= o.beyond_depth);
        let env_zone = me.zone_envelope.filter(|_| wrinkled);
        let l_p = sc.map(|c| c.l_p);
        let e_unit = sc.map(|c| c.energy_to_si(1.0));
        let dimless = |v: Option<f64>, u: Option<f64>| match (v, u) {
            (Some(v), Some(u)) => num(v / u),
            _ => String::new(),
        };
        let row = [
            s.step.to_string(),
            num(s.depth),
            opt(sc.map(|c| c.depth_to_dimensionless(s.depth))),
            num(s.force),
            opt(sc.map(|c| c.force_to_dimensionless(s.force))),
            me.m.map(|m| m.to_string()).unwrap_or_default(),
            num(me.m_fraction),
            num(me.amplitude),
            num(me.amplitude / t),
            num(me.amplitude_radius),
            opt(env_zone.map(|z| z.0)),
            opt(env_zone.map(|z| z.1)),
            opt(me.zone_hoop.map(|z| z.0)),
            opt(me.zone_hoop.map(|z| z.1)),
            dimless(env_zone.map(|z| z.0), l_p),
            dimless(env_zone.map(|z| z.1), l_p),
            dimless(me.zone_hoop.map(|z| z.0), l_p),
            dimless(me.zone_hoop.map(|z| z.1), l_p),
            num(me.stretching),
            num(me.bending),
            num(me.gas),
            dimless(Some(me.stretching), e_unit),
            dimless(Some(me.bending), e_unit),
            dimless(Some(me.gas), e_unit),
            opt(s.stability.as_ref().map(|st| st.lowest())),
            s.stability
                .as_ref()
                .and_then(|st| st.mode_m)
                .map(|m| m.to_string())
                .unwrap_or_default(),
            s.stats.stable.to_string(),
            s.switched.to_string(),
        ];
        out.push_str(&row.join(","));
        out.push('\n');
    }
    Ok(write_atomic(path, out.as_bytes())?)
}

/// `profile_NNNN.csv` and `spectrum_NNNN.csv` of one state.
pub fn write_profiles(
    dir: &Path,
    cfg: &SimConfig,
    model: &ShellModel,
    x: &[f64],
    step: &StepResult,
    inflated_volume: f64,
) -> Result<()> {
    let reference = InflatedReference::new(cfg, inflated_volume);
    let (_, profile) = measure(model, x, reference.strain, reference.lift, inflated_volume);
    let sc = scales(cfg);
    let depth = step.depth;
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
    write_atomic(
        dir.join(format!("profile_{:04}.csv", step.step)),
        p.as_bytes(),
    )?;
    Ok(write_atomic(
        dir.join(format!("spectrum_{:04}.csv", step.step)),
        sp.as_bytes(),
    )?)
}
