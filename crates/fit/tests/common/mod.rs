//! Shared by the tests: one model with its tables cached under the target folder (so that
//! the tests of a run, and later runs, tabulate once).

#![allow(dead_code)]

use shellindent_fit::force_model::{ForceModel, Join};
use std::sync::OnceLock;

pub fn model() -> &'static ForceModel {
    static M: OnceLock<ForceModel> = OnceLock::new();
    M.get_or_init(|| {
        let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("fit-cache");
        ForceModel::new(Join::Continuous, Some(dir)).expect("the model tables build")
    })
}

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

/// A small deterministic Gaussian generator (xorshift64* and Box–Muller): the tests need
/// reproducible noise, not a statistics library.
pub struct Gauss(u64);

impl Gauss {
    pub fn new(seed: u64) -> Self {
        Gauss(seed.wrapping_mul(0x9E3779B97F4A7C15) | 1)
    }
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = self.0.wrapping_mul(0x2545F4914F6CDD1D);
        ((r >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    pub fn normal(&mut self) -> f64 {
        let (a, b) = (self.uniform(), self.uniform());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }
}
