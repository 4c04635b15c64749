//! The linear stability of the indented shell with bending (`shellindent_theory::stability`,
//! as `shellindent stability`): the true onset of wrinkling Δ_c(τ) = min over integer m ≥ 2
//! of the neutral depth Δ_n(m; τ), the wrinkle number m_c there, the continuous minimum
//! (m real) and the hoop-stress onset of the same base state.
//!
//! Several τ are solved in increasing order, each started from the previous one's
//! neighbourhood (`stability::onset_from`, the continuation of the program's τ ranges), and
//! returned in the caller's order.

use super::{increasing, unsort, Failure};
use shellindent_theory::stability::{onset_from, StabilityOnset};

/// The onset of wrinkling at one τ.
#[derive(Debug, Clone)]
pub struct Stability {
    pub tau: f64,
    pub delta_c: f64,
    pub m_c: u32,
    pub m_c_continuous: f64,
    pub delta_c_continuous: f64,
    pub hoop_onset: f64,
    /// The neutral points (m, Δ_n(m)) computed on the way, sorted by m.
    pub neutral: Vec<(f64, f64)>,
    pub dense_solves: usize,
}

impl From<&StabilityOnset> for Stability {
    fn from(o: &StabilityOnset) -> Self {
        Stability {
            tau: o.tau,
            delta_c: o.delta_c,
            m_c: o.m_c,
            m_c_continuous: o.m_c_continuous,
            delta_c_continuous: o.delta_c_continuous,
            hoop_onset: o.hoop_onset,
            neutral: o.neutral.clone(),
            dense_solves: o.dense_solves,
        }
    }
}

/// The onset at every τ of `taus`, solved in increasing τ, results in the order of `taus`.
/// Every τ is checked first (the library's range (4, 1e6], the program's message), so that
/// a bad one fails before any solve.
pub fn stability(taus: &[f64]) -> Result<Vec<Stability>, Failure> {
    if let Some(&t) = taus
        .iter()
        .find(|t| !(t.is_finite() && **t > 4.0 && **t <= 1e6))
    {
        return Err(Failure::BadInput(format!(
            "tau = {t} is out of range: tau must lie in (4, 1e6] (at tau <= 4 the axisymmetric far field changes type)"
        )));
    }
    let order = increasing(taus);
    let mut prev: Option<StabilityOnset> = None;
    let mut sorted = Vec::with_capacity(taus.len());
    for &i in &order {
        let o = onset_from(taus[i], prev.as_ref()).map_err(Failure::from)?;
        sorted.push(Stability::from(&o));
        prev = Some(o);
    }
    unsort(&order, sorted)
}
