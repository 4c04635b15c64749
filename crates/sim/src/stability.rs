//! Stability along the loading path: the lowest eigenpairs of the Hessian at each converged
//! state ([`crate::modes`]), the azimuthal number of a mode or of a state
//! ([`crate::spectrum`] of the normal component), the onset where the lowest eigenvalue
//! crosses zero, and the perturbation along the critical mode that switches onto the
//! wrinkled branch.
//!
//! # Onset
//! Along the axisymmetric branch the lowest eigenvalue λ₁(δ) of `H v = λ M v` is positive and
//! decreases; the branch loses stability where λ₁ = 0 (a simple bifurcation; the critical
//! mode has an azimuthal number m_c ≥ 1 and, on a perfect axisymmetric shell, comes as a
//! degenerate cos/sin pair). Bracketed between the last stable state `(δ_a, λ_a > 0)` and a
//! state of the same branch with `λ_b < 0`, the crossing is located by linear interpolation
//! `δ_c = δ_a + λ_a (δ_b − δ_a)/(λ_a − λ_b)` after the bracket has been narrowed by halving
//! the load increment (error O((δ_b − δ_a)²) for a smooth λ₁). Without an unstable state of
//! the branch (the solver left it) δ_c is extrapolated linearly from the last two stable
//! states.
//!
//! The interpolation follows the critical mode: at the stable end λ_a is that mode's own
//! eigenvalue, the Rayleigh quotient `vᵀ H(δ_a) v / vᵀ M v` of the unstable end's lowest
//! eigenvector `v` (one Hessian product; exact to second order in the change of the mode
//! across the bracket), not the stable end's λ₁, which may belong to another mode (on the
//! 66.5k-node τ = 52.5 mesh an m = 11 mode at 1.872e6 Pa/m while the critical mode is m = 10:
//! the crossing of λ₁ was interpolated at Δ 3.758 where the m = 10 values put it at 3.775).

use crate::model::ShellModel;
use crate::modes::{lowest_eigenpairs, EigenError, EigenOptions, Eigenpairs};
use crate::solver::Factorizer;
use crate::spectrum::{dominant_m, ring_spectra};
use serde::{Deserialize, Serialize};

/// Modes up to this azimuthal number are analysed.
pub const M_MAX: usize = 200;

/// Stability of one converged state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Stability {
    /// lowest eigenvalues of `H v = λ M v`, ascending \[Pa/m\]
    pub eigenvalues: Vec<f64>,
    /// dominant azimuthal number of the lowest mode's normal component
    pub mode_m: Option<usize>,
    /// fraction of the lowest mode's non-axisymmetric power in `mode_m`
    pub mode_m_fraction: f64,
    /// Lanczos steps spent
    pub lanczos_steps: usize,
}

impl Stability {
    /// The lowest eigenvalue.
    pub fn lowest(&self) -> f64 {
        self.eigenvalues.first().copied().unwrap_or(f64::NAN)
    }
}

/// The onset of wrinkling found on the loading path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Onset {
    /// δ_c \[m\]
    pub depth: f64,
    /// the last stable depth of the axisymmetric branch and its lowest eigenvalue
    pub stable_depth: f64,
    /// λ₁ at `stable_depth` \[Pa/m\] (None: no stable indented state was tracked)
    pub stable_eigenvalue: Option<f64>,
    /// the eigenvalue of the critical mode at `stable_depth`: the Rayleigh quotient there of
    /// the unstable end's lowest eigenvector \[Pa/m\] (None where not computed); the
    /// interpolation uses it instead of λ₁, which may belong to another mode
    #[serde(default)]
    pub stable_critical_eigenvalue: Option<f64>,
    /// the first depth beyond (unstable state of the branch, or where the solver left it)
    pub beyond_depth: f64,
    /// λ₁ there, if an unstable state of the branch was solved \[Pa/m\]
    pub beyond_eigenvalue: Option<f64>,
    /// azimuthal number of the critical mode
    pub m: Option<usize>,
    /// how δ_c was found: `"interpolated"` (sign change bracketed) or `"extrapolated"`
    pub method: String,
    /// whether the run switched branch along the critical mode (false: the Newton solver
    /// left the axisymmetric branch by itself)
    pub switched: bool,
}

/// Normal component `v_i · N_i` of the node part of a DOF vector, `N_i` the outward unit
/// normal of the reference sphere at node `i`.
pub fn normal_component(model: &ShellModel, v: &[f64]) -> Vec<f64> {
    model
        .mesh
        .nodes
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            (v[3 * i] * p[0] + v[3 * i + 1] * p[1] + v[3 * i + 2] * p[2]) / r
        })
        .collect()
}

/// Normal displacement `(x_i − X_i)·N_i` of a state.
pub fn normal_displacement(model: &ShellModel, x: &[f64]) -> Vec<f64> {
    let u: Vec<f64> = (0..3 * model.n_nodes())
        .map(|d| x[d] - model.x_ref[d])
        .collect();
    normal_component(model, &u)
}

/// Dominant azimuthal number of the normal component of `v`.
pub fn azimuthal_number(model: &ShellModel, v: &[f64]) -> Option<(usize, f64)> {
    dominant_m(&ring_spectra(
        &model.mesh,
        &normal_component(model, v),
        M_MAX,
    ))
}

/// Residual tolerance of [`analyse`]'s eigen-solves (`EigenOptions::tol`).
pub const EIGEN_TOLERANCE: f64 = 1e-7;
/// Lanczos step limit of [`analyse`]'s eigen-solves.
pub const EIGEN_MAX_STEPS: usize = 300;

/// Lowest eigenpairs at a state with assembled Hessian `hval`, and their summary.
pub fn analyse(
    model: &ShellModel,
    fact: &mut Factorizer,
    hval: &[f64],
    metric: &[f64],
    count: usize,
    factored_at_zero: bool,
) -> Result<(Stability, Eigenpairs), EigenError> {
    let opts = EigenOptions {
        count,
        max_steps: EIGEN_MAX_STEPS,
        tol: EIGEN_TOLERANCE,
        factored_at_zero,
        first_shift: None,
    };
    analyse_with(model, fact, hval, metric, &opts)
}

/// [`analyse`] with the eigen-solve's options given: a shift to try first
/// (`EigenOptions::first_shift`; at an unstable state 1.5 λ₁ of a nearby unstable state
/// saves the failed factorizations of the decades above λ₁), another tolerance.
pub fn analyse_with(
    model: &ShellModel,
    fact: &mut Factorizer,
    hval: &[f64],
    metric: &[f64],
    opts: &EigenOptions,
) -> Result<(Stability, Eigenpairs), EigenError> {
    let started = std::time::Instant::now();
    let ep = lowest_eigenpairs(model, fact, hval, metric, opts);
    if std::env::var_os("SHELLINDENT_NEWTON_TRACE").is_some() {
        match &ep {
            Ok(e) => eprintln!(
                "eigen: {} Lanczos steps, {} factorizations, shift {:.3e}, values {:?}, {:.1} s",
                e.steps,
                e.factorizations,
                e.shift,
                e.values,
                started.elapsed().as_secs_f64()
            ),
            Err(e) => eprintln!("eigen: failed ({e})"),
        }
    }
    let ep = ep?;
    let (m, frac) = ep
        .vectors
        .first()
        .and_then(|v| azimuthal_number(model, v))
        .map(|(m, f)| (Some(m), f))
        .unwrap_or((None, 0.0));
    Ok((
        Stability {
            eigenvalues: ep.values.clone(),
            mode_m: m,
            mode_m_fraction: frac,
            lanczos_steps: ep.steps,
        },
        ep,
    ))
}

/// The mode scaled so that its largest normal component is `amplitude` \[m\].
pub fn scaled_mode(model: &ShellModel, v: &[f64], amplitude: f64) -> Vec<f64> {
    let w = normal_component(model, v);
    let top = w.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let s = if top > 0.0 { amplitude / top } else { 0.0 };
    v.iter().map(|x| x * s).collect()
}

/// δ_c from a bracket (interpolation) or from two stable states (extrapolation).
pub fn crossing(a: (f64, f64), b: (f64, f64)) -> f64 {
    let ((da, la), (db, lb)) = (a, b);
    if la == lb {
        return 0.5 * (da + db);
    }
    da + la * (db - da) / (la - lb)
}

/// Whether the lowest eigenpairs are worth computing at a stable state of the
/// axisymmetric branch at depth `d` (load step `step`), given the `(δ, λ₁)` of the stable
/// indented states analysed so far. The Cholesky certificate of every accepted state
/// already says whether it is stable (a loss of stability is never missed); the
/// eigenvalues serve to locate the onset (λ₁ at the last stable state before the crossing)
/// and to name its mode. So: always with fewer than two analysed states; otherwise when the
/// crossing extrapolated linearly from the last two (`crossing`) lies within two load
/// steps of `d`, or `d` has gone half the way from the last analysed depth to that crossing
/// (λ₁(δ) falls faster than linearly before the onset — measured: 3.45e6 Pa/m at Δ = 3.50,
/// −4.8e7 at 3.63 on a 0.2 rad cap — so the prediction is refreshed geometrically), or three
/// load steps have passed without a predicted crossing (λ₁ not decreasing).
pub fn eigen_worthwhile(analysed: &[(f64, f64)], d: f64, step: f64) -> bool {
    let n = analysed.len();
    if n < 2 {
        return true;
    }
    let (a, b) = (analysed[n - 2], analysed[n - 1]);
    if b.1 <= 0.0 || b.0 <= a.0 {
        return true;
    }
    if b.1 >= a.1 {
        return d - b.0 >= 3.0 * step;
    }
    let dc = crossing(a, b);
    d + 2.0 * step >= dc || d - b.0 >= 0.5 * (dc - b.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The eigen-solve is skipped far from the extrapolated crossing and done within two
    /// steps of it, halfway to it, and where λ₁ does not fall.
    #[test]
    fn eigenpairs_near_the_predicted_onset_only() {
        // λ = 10 (5 − δ): crossing at δ = 5, analysed at 1 and 1.5, steps of 0.25
        let l = |d: f64| 10.0 * (5.0 - d);
        let h = [(1.0, l(1.0)), (1.5, l(1.5))];
        assert!(eigen_worthwhile(&h[..1], 1.75, 0.25));
        assert!(!eigen_worthwhile(&h, 1.75, 0.25));
        assert!(!eigen_worthwhile(&h, 3.0, 0.25));
        // halfway from 1.5 to 5
        assert!(eigen_worthwhile(&h, 3.25, 0.25));
        // within two steps of the crossing (with big steps)
        assert!(eigen_worthwhile(&h, 2.0, 1.5));
        // λ₁ rising: every three steps
        let up = [(1.0, 1.0), (1.5, 2.0)];
        assert!(!eigen_worthwhile(&up, 2.0, 0.25));
        assert!(eigen_worthwhile(&up, 2.25, 0.25));
    }

    #[test]
    fn crossing_of_a_line_is_exact() {
        // λ = 3 (2 − δ): zero at δ = 2, from either side or from one side
        let l = |d: f64| 3.0 * (2.0 - d);
        assert!((crossing((1.0, l(1.0)), (2.5, l(2.5))) - 2.0).abs() < 1e-15);
        assert!((crossing((1.0, l(1.0)), (1.5, l(1.5))) - 2.0).abs() < 1e-15);
    }
}
