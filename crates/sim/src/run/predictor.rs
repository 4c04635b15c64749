//! The first guess of a load step's Newton solve: the tangent `dx/dδ` of the equilibrium
//! path from the Hessian's factor (`solver.predictor = "tangent"`, the default), or the
//! secant through the last two accepted states (in [`super::continuation`]).
//!
//! The path is g_f(x(δ)) = 0 over the free DOFs with the pole held at z₀ − δ; differentiated
//! in δ, H_ff t_f = −∂g_f/∂δ with t = dx/dδ. The predictor `x + Δδ t` is off the next
//! equilibrium by ½Δδ² x'' against Δδ² x'' for the secant over the last increment (Taylor
//! expansion of x(δ ± Δδ)), and it costs one assembly and one triangular solve with the
//! factor a solve ends with (the certificate of its final state).

use crate::energy_problem::EnergyProblem;
use crate::model::ShellModel;
use crate::solver::{Newton, PhasePin};

/// `dx/dδ` at the converged state `x` with the pole prescribed (the first load step: the
/// inflated state's factor may be gone, so its Hessian is assembled and factorized here).
/// Generic over the problem: the whole shell, or one sector ([`super::sectors`]).
pub(super) fn first_step_tangent<M: EnergyProblem>(
    model: &M,
    newton: &mut Newton,
    x: &[f64],
    pole_z: usize,
    eps: f64,
) -> Option<Vec<f64>> {
    let mut g0 = vec![0.0; x.len()];
    let mut h = vec![0.0; model.pattern().nnz()];
    model.assemble(x, &mut g0, &mut h);
    if !newton.fact.factorize(model, &h) {
        return None;
    }
    Some(tangent_with_held_factor(model, newton, x, pole_z, eps))
}

/// `dx/dδ` at the state `x` with the factor that `newton` holds, which must be that of the
/// Hessian at `x` (the certificate a solve ends with): `t_f = −H_ff⁻¹ ∂g_f/∂δ`, the
/// right-hand side by the central difference `(g_f(z_pole − eps) − g_f(z_pole + eps))/(2 eps)`
/// (two assemblies and one triangular solve). Central, not forward: near the point load
/// ∂g/∂δ changes by ~1 % over a pole motion of 1e-3 h_min (measured on the 0.3 rad cap of
/// the test below: the forward difference put a 0.9 % error in dx/dδ, linear in eps).
pub(super) fn tangent_with_held_factor<M: EnergyProblem>(
    model: &M,
    newton: &mut Newton,
    x: &[f64],
    pole_z: usize,
    eps: f64,
) -> Vec<f64> {
    let n = x.len();
    let mut h = vec![0.0; model.pattern().nnz()];
    let gradient_at = |dz: f64, h: &mut [f64]| {
        let mut xp = x.to_vec();
        xp[pole_z] += dz;
        let mut g = vec![0.0; n];
        model.assemble(&xp, &mut g, h);
        g
    };
    // δ grows as the pole goes down (z_pole = z₀ − δ)
    let deeper = gradient_at(-eps, &mut h);
    let shallower = gradient_at(eps, &mut h);
    let mut t: Vec<f64> = (0..n)
        .map(|d| {
            if model.fixed()[d] {
                0.0
            } else {
                -(deeper[d] - shallower[d]) / (2.0 * eps)
            }
        })
        .collect();
    newton.fact.solve(&mut t);
    for (d, v) in t.iter_mut().enumerate() {
        if model.fixed()[d] || !v.is_finite() {
            *v = 0.0;
        }
    }
    t
}

/// `t` less its component along the rotation generator of the wrinkled state `x`
/// ([`PhasePin`]): the Hessian is nearly singular along the rotation of the pattern, so
/// `H⁻¹` may carry an arbitrary turn that the next solve's pin would then hold.
pub(super) fn without_rotation(model: &ShellModel, x: &[f64], t: &mut [f64]) {
    if let Some(pin) = PhasePin::at(model, x) {
        let g = pin.generator();
        let tg: f64 = t.iter().zip(g).map(|(a, b)| a * b).sum();
        let gg: f64 = g.iter().map(|b| b * b).sum();
        for (a, b) in t.iter_mut().zip(g) {
            *a -= tg / gg * b;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::SimConfig;
    use crate::run::build_model;
    use crate::run::setup::newton_options;

    /// The tangent from the held factor against the central difference of three converged
    /// equilibria at δ and δ ± h (an independent route: Newton solves, no linearization), on
    /// a 0.3 rad cap of the paper's shell at δ = 2 mm. Measured: the difference falls from
    /// 4.3e-4 to 1.3e-4 of |dx/dδ| = 0.95 over the coordinates as h halves from 2e-4 to
    /// 1e-4 m (second order: the central difference's own h² error), 2.8e-3 → 1.2e-3 over
    /// the edge angles; the predictor x + h t lands 160× (angles 58×) nearer the equilibrium
    /// at δ + h than x. (The forward difference of ∂g/∂δ the first version used left a
    /// 0.9 % error that did not fall with h.)
    #[test]
    fn tangent_is_the_derivative_of_the_equilibrium_path() {
        let mut cfg = SimConfig::default();
        cfg.mesh.cap_angle = 0.3;
        cfg.mesh.h_min = 2e-3;
        cfg.mesh.r_fine = 5e-3;
        cfg.mesh.h_max = 2e-2;
        let (mut model, pole, mut x) = build_model(&cfg).expect("model");
        let mut opts = newton_options(&cfg);
        opts.rtol = 1e-12;
        opts.stagnation_tol = 1e-10;
        let mut newton = Newton::new(&model).expect("factorizer");
        assert!(newton.solve(&model, &mut x, &opts).at_stable_equilibrium());
        let pole_z = 3 * pole + 2;
        model.fixed[pole_z] = true;
        let z0 = x[pole_z];
        let at = |newton: &mut Newton, x: &[f64], depth: f64| {
            let mut y = x.to_vec();
            y[pole_z] = z0 - depth;
            let st = newton.solve(&model, &mut y, &opts);
            assert!(st.at_stable_equilibrium(), "{st:?}");
            y
        };
        let d0 = 2e-3;
        let x0 = at(&mut newton, &x, d0);
        // the factor held is the certificate of x0's Hessian, as after an accepted load step
        let t = tangent_with_held_factor(&model, &mut newton, &x0, pole_z, 1e-3 * cfg.mesh.h_min);
        let free: Vec<usize> = (0..x0.len()).filter(|&d| !model.fixed[d]).collect();
        // max |f| over the free coordinates (angles: `true`)
        let max = |f: &dyn Fn(usize) -> f64, angles: bool| {
            free.iter()
                .filter(|&&d| model.is_angle(d) == angles)
                .fold(0.0f64, |a, &d| a.max(f(d).abs()))
        };
        let mut errs = vec![];
        for h in [2e-4, 1e-4] {
            let xp = at(&mut newton, &x0, d0 + h);
            let xm = at(&mut newton, &x0, d0 - h);
            for angles in [false, true] {
                let scale = max(&|d| (xp[d] - xm[d]) / (2.0 * h), angles);
                let err = max(&|d| t[d] - (xp[d] - xm[d]) / (2.0 * h), angles);
                let miss_tangent = max(&|d| x0[d] + h * t[d] - xp[d], angles);
                let miss_constant = max(&|d| x0[d] - xp[d], angles);
                assert!(scale > 0.1, "the path moves: |dx/dδ| = {scale}");
                assert!(
                    err < if angles { 5e-3 } else { 1e-3 } * scale,
                    "tangent off the central difference by {err} of {scale}"
                );
                assert!(
                    miss_tangent < 0.05 * miss_constant,
                    "predictor misses by {miss_tangent}, the unchanged state by {miss_constant}"
                );
                errs.push(err);
            }
        }
        // second order in h over the coordinates: the tangent's own error is below the
        // central difference's
        assert!(errs[2] < 0.35 * errs[0], "{errs:?}");
    }
}
