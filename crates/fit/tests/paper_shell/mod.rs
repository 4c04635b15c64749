//! The paper's shell and the force the model gives it, in SI units: the synthetic
//! measurements of the recovery and coverage tests.

use shellindent_fit::force_model::ForceModel;

/// The paper's shell: p = 0.1 MPa, Y = Et = 70 GPa × 0.3 mm, R = 1 m, t = 0.3 mm, ν = 0.3.
pub const P: f64 = 1e5;
pub const Y: f64 = 70e9 * 3e-4;
pub const R: f64 = 1.0;
pub const T: f64 = 3e-4;
pub const NU: f64 = 0.3;

/// τ = p R² √(12(1 − ν²))/(Y t).
pub fn tau(p: f64, y: f64) -> f64 {
    p * R * R * (12.0 * (1.0 - NU * NU)).sqrt() / (y * T)
}

/// The model force f = p R δ K(Δ; τ) (N) at depth δ (m).
pub fn force(model: &ForceModel, p: f64, y: f64, depth: f64, with_bending: bool) -> f64 {
    let u = (depth * y / (p * R * R)).ln();
    let v = with_bending.then(|| tau(p, y).ln());
    let k = model.stiffness(u, v).expect("in range");
    p * R * depth * k.y.exp()
}
