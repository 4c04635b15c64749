//! The inflation: the shell brought to its pressure `p` before any indentation, in one
//! solve or, where that fails, with the pressure ramped by halving the increment; a solve
//! cut by `max_iter` goes on from its last iterate at the same pressure
//! ([`super::descent_continuation`]). The inflated state is the loading path's step 0, the
//! reference of the depth δ (measured from the inflated pole) and of the gas energy.

use super::descent_continuation::DescentContinuation;
use super::setup::{indenter_force, step_result};
use super::{InflatedReference, RunError, StepResult};
use crate::config::SimConfig;
use crate::model::ShellModel;
use crate::solver::{Newton, NewtonOptions};

/// Inflates `model` from the state `x` to its pressure (module documentation) and returns
/// the inflated state's record, step 0; `x` becomes the inflated state.
pub(super) fn inflate(
    cfg: &SimConfig,
    model: &mut ShellModel,
    newton: &mut Newton,
    opts: &NewtonOptions,
    pole: usize,
    x: &mut Vec<f64>,
) -> Result<StepResult, RunError> {
    let p_full = model.pressure;
    let mut p_done = 0.0;
    let mut dp = p_full;
    let mut solves = 0;
    let mut last = None;
    let mut cut = DescentContinuation::new(cfg.solver.max_continuations);
    while p_done < p_full || solves == 0 {
        let trial_p = (p_done + dp).min(p_full);
        model.pressure = trial_p;
        let mut xt = cut.take().map(|c| c.1).unwrap_or_else(|| x.clone());
        let st = newton.solve(model, &mut xt, opts);
        solves += 1;
        if cut.keep(&st, trial_p, &xt) {
            // cut by max_iter: the same pressure again from its last iterate
            continue;
        }
        let st = cut.finish(st);
        if st.status.is_success() || st.at_stable_equilibrium() {
            *x = xt;
            p_done = trial_p;
            last = Some(st);
            if p_full == 0.0 {
                break;
            }
        } else {
            dp *= 0.5;
            if solves > 4 * cfg.solver.max_halvings + 4 {
                return Err(RunError::Solver {
                    step: 0,
                    depth: 0.0,
                    stats: Box::new(st),
                    lowest_eigenvalue: None,
                });
            }
        }
    }
    let st = last.ok_or(RunError::Linear("no inflation solve".into()))?;
    let reference = InflatedReference::new(cfg, f64::NAN);
    Ok(step_result(
        model,
        x,
        indenter_force(model, x, newton.gradient(), pole),
        0,
        0.0,
        st,
        solves,
        &reference,
    ))
}
