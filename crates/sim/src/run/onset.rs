//! Onset bookkeeping of the loading path: the eigenpairs of a recorded state computed
//! afresh, and the onset located from the stable states before the first wrinkled one.

use super::StepResult;
use crate::model::ShellModel;
use crate::modes::EigenOptions;
use crate::solver::Newton;
use crate::stability::{analyse_with, crossing, Onset, Stability};

/// The lowest eigenpairs' summary at the state `x` (assembled and factorized anew).
pub(super) fn stability_at(
    model: &ShellModel,
    newton: &mut Newton,
    x: &[f64],
    metric: &[f64],
    opts: &EigenOptions,
) -> Option<Stability> {
    let mut g = vec![0.0; x.len()];
    let mut h = vec![0.0; model.pattern.nnz()];
    model.assemble(x, &mut g, &mut h);
    let opts = EigenOptions {
        factored_at_zero: false,
        ..*opts
    };
    analyse_with(model, &mut newton.fact, &h, metric, &opts)
        .ok()
        .map(|(s, _)| s)
}

/// The onset from the stable steps before the first wrinkled state `r` (see
/// [`crate::stability`]): interpolated if an unstable state of the branch was solved beyond
/// the last stable one; otherwise extrapolated from the last two stable states if the lowest
/// mode of both has the azimuthal number of `r` (the same eigenvalue branch: the lowest
/// eigenvalue further from the onset may belong to a long-wave membrane mode, and a line
/// through eigenvalues of two different modes means nothing); else the midpoint between the
/// last stable state and `r`.
pub(super) fn locate_onset(
    steps: &[StepResult],
    beyond: Option<(f64, f64)>,
    r: &StepResult,
) -> Onset {
    let stable: Vec<(f64, f64, Option<usize>)> = steps
        .iter()
        .filter(|s| s.step > 0)
        .filter_map(|s| {
            s.stability
                .as_ref()
                .map(|st| (s.depth, st.lowest(), st.mode_m))
        })
        .filter(|(_, l, _)| *l > 0.0)
        .collect();
    let last = stable.last().copied().unwrap_or((0.0, 0.0, None));
    let m = r.wrinkle_m;
    let n = stable.len();
    let same_mode = n >= 2 && m.is_some() && stable[n - 2].2 == m && last.2 == m;
    // an unstable state bisected on its certificate alone has no λ₁ (NaN)
    let beyond_eigenvalue = beyond.map(|b| b.1).filter(|l| l.is_finite());
    let (depth, method) = match beyond {
        Some(b) if b.0 > last.0 && b.1.is_finite() => {
            (crossing((last.0, last.1), b), "interpolated")
        }
        _ if same_mode => (
            crossing((stable[n - 2].0, stable[n - 2].1), (last.0, last.1)).min(r.depth),
            "extrapolated",
        ),
        _ => (0.5 * (last.0 + r.depth), "midpoint"),
    };
    Onset {
        depth,
        stable_depth: last.0,
        stable_eigenvalue: (last.0 > 0.0).then_some(last.1),
        beyond_depth: beyond.map(|b| b.0).unwrap_or(r.depth),
        beyond_eigenvalue,
        m,
        method: method.into(),
        switched: r.switched,
    }
}

/// The λ₁ of the bracket's unstable end where it was bisected on its certificate alone
/// (NaN in `beyond`; its state kept in `state`): analysed now, with the first shift `opts`
/// carries, that the onset can be interpolated.
pub(super) fn complete_beyond(
    model: &ShellModel,
    newton: &mut Newton,
    metric: &[f64],
    opts: &EigenOptions,
    beyond: &mut Option<(f64, f64)>,
    state: &mut Option<Vec<f64>>,
) {
    if let (Some(b), Some(xb)) = (beyond.as_mut(), state.take()) {
        if b.1.is_nan() {
            if let Some(st) = stability_at(model, newton, &xb, metric, opts) {
                b.1 = st.lowest();
            }
        }
    }
}
