//! The loading path of the whole shell: inflation at pressure `p` ([`super::inflation`]), then
//! the depth δ imposed step by step ([`super::loading_path`]: the load step's attempts, with
//! a secant (first: tangent) predictor), the onset bracketed and bisected where the lowest
//! eigenvalue of the Hessian crosses zero ([`super::onset_bracket`], see
//! [`crate::stability`]), the branch switched along the critical mode
//! ([`super::branch_switch`]) and each accepted state recorded ([`super::recording`]).
//! A run resumes from a [`Checkpoint`] of the same configuration (re-spaced onto another
//! `[indent]` spacing, [`super::respacing`]); the sector run is [`super::sectors`].

use super::inflation::inflate;
use super::loading_path::LoadPath;
use super::predictor::first_step_tangent;
use super::respacing::{ends_its_step, respace};
use super::setup::newton_options;
use super::{build_model, Checkpoint, Progress, RunError, RunResult, StepResult};
use crate::config::SimConfig;
use crate::model::ShellModel;
use crate::solver::Newton;

/// Runs inflation and indentation; `resume` continues from a checkpoint of the same
/// configuration. The observer sees every converged step. With `[symmetry] sectors` the
/// path is that of [`super::sectors::run_sectors`] (one sector, m imposed).
pub fn run(
    cfg: &SimConfig,
    resume: Option<Checkpoint>,
    observer: &mut dyn FnMut(Progress<'_>),
) -> Result<RunResult, RunError> {
    if cfg.symmetry.sectors >= 2 {
        cfg.validate()?;
        return super::sectors::run_sectors(cfg, resume, observer);
    }
    let (mut model, pole, mut x) = build_model(cfg)?;
    observer(Progress::Setup {
        nodes: model.n_nodes(),
        dofs: model.ndof(),
    });
    let mut newton = Newton::new(&model).map_err(RunError::Linear)?;
    let pole_z = 3 * pole + 2;
    let point = cfg.indent.tip_radius == 0.0;
    let (steps, x_prev, onset, z0) = if let Some(ck) = resume {
        if !cfg.continues(&ck.config) {
            return Err(RunError::Checkpoint(
                "configuration differs (only [indent] depth and steps and the [solver] controls may change on resume)".into(),
            ));
        }
        if ck.x.len() != x.len() {
            return Err(RunError::Checkpoint(format!(
                "state has {} values, model {}",
                ck.x.len(),
                x.len()
            )));
        }
        x = ck.x;
        let mut steps = ck.steps;
        respace(&mut steps, cfg.indent.depth, cfg.indent.steps)?;
        model.fixed[pole_z] = point;
        (steps, ck.x_prev, ck.onset, ck.z_inflated)
    } else {
        let opts = newton_options(cfg);
        let inflated = inflate(cfg, &mut model, &mut newton, &opts, pole, &mut x)?;
        let ck = Checkpoint {
            config: cfg.clone(),
            steps: vec![inflated],
            z_inflated: x[pole_z],
            x: x.clone(),
            x_prev: None,
            onset: None,
        };
        report_step(observer, &model, &ck);
        model.fixed[pole_z] = point;
        (ck.steps, None, None, x[pole_z])
    };
    // tangent predictor for the first indentation step (no history for the secant yet)
    // (with a tip: the point load's tangent, the pole held at the tip's lowest point)
    let tangent = if x_prev.is_none() {
        model.fixed[pole_z] = true;
        let t = first_step_tangent(&model, &mut newton, &x, pole_z, 1e-3 * cfg.mesh.h_min);
        model.fixed[pole_z] = point;
        t
    } else {
        None
    };
    let first = first_load_step(cfg, &steps);
    let mut path = LoadPath::new(
        cfg, model, newton, pole, z0, x, x_prev, steps, onset, tangent,
    );
    for k in first..=cfg.indent.steps {
        path.load_step(k, observer)?;
    }
    Ok(path.finish())
}

/// Hand the last recorded step of `ck` to the observer, with the checkpoint.
pub(super) fn report_step(
    observer: &mut dyn FnMut(Progress<'_>),
    model: &ShellModel,
    ck: &Checkpoint,
) {
    observer(Progress::Step {
        result: &ck.steps[ck.steps.len() - 1],
        model,
        checkpoint: ck,
    });
}

/// The load step a run starts with: 1, the one after the last recorded, or the last
/// recorded itself where its last state lies inside it (a resumed run re-spaced onto other
/// steps, [`super::respacing`], whose `respace` has refused states beyond the depth).
pub(super) fn first_load_step(cfg: &SimConfig, steps: &[StepResult]) -> usize {
    match steps.last().filter(|s| s.step > 0) {
        None => 1,
        Some(last) if ends_its_step(last, cfg.indent.depth, cfg.indent.steps) => last.step + 1,
        Some(last) => last.step,
    }
}
