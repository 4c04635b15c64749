//! The onset at one τ with the banded method ([`super::banded`]): the base states of one τ
//! share one mesh (solved without refinement from a reference state, so that λ(Δ, m) is
//! smooth in Δ, by the chord method of [`super::fixed_mesh`] from the secant through the two
//! nearest states), and
//!
//! 1. the continuous minimum: Λ(Δ) = min over real m of λ(Δ, m) (successive parabolic
//!    interpolation in m, restarted at each Δ from the previous minimizer) vanishes at
//!    Δ_c,cont, where ∂λ/∂m = 0 too, i.e. at the minimum of Δ_n(m) (Δ_n is defined by
//!    λ(Δ_n(m), m) = 0 and dΔ_n/dm = −λ_m/λ_Δ); the zero of Λ by the secant method, its
//!    second point a Newton step with the slope dΛ/dΔ of the previous τ when continuing;
//! 2. Δ_n at the two integers around m_c,cont by the secant method on λ(·, m), from the
//!    states of step 1;
//! 3. the hoop-stress onset, the zero of the least σ_θθ, by the secant method on its own
//!    chain of states (its mesh refined once at the predicted onset).
//!
//! Every secant iteration stops when the step falls below 1e-9 Δ relative (the discretization error of Δ_n is ~3e-9 relative, [`banded::STEP`]).

use super::banded::{self, ModeGrid};
use super::base::{self, BaseState, IM, ITH, IZ};
use super::fixed_mesh::FixedMesh;
use crate::TheoryError;

/// Residual tolerance of the adaptive base-state solves (Δ_n at τ = 52.5, m = 10 agrees with
/// the 1e-9 state to 1e-10).
pub(crate) const BASE_TOL: f64 = 1e-8;

/// Relative step at which a secant iteration stops.
const DELTA_TOL: f64 = 1e-9;

/// The states of one τ on one mesh and the eigenvalues computed on them.
pub(crate) struct Chain {
    pub grid: ModeGrid,
    /// The states, each with its cached (m, λ) values.
    states: Vec<(BaseState, Vec<(f64, f64)>)>,
    /// Every mode computed: (state, m, the eigenvalue with its nodes and mode).
    modes: Vec<(usize, f64, banded::BandedEigen)>,
    pub eigen_solves: usize,
    pub base_solves: usize,
    /// The chord solver of the states on the reference's mesh.
    fixed: FixedMesh,
}

impl Chain {
    pub fn new(reference: BaseState) -> Self {
        Chain {
            grid: ModeGrid::new(&reference),
            fixed: FixedMesh::new(&reference, BASE_TOL),
            states: vec![(reference, vec![])],
            modes: vec![],
            eigen_solves: 0,
            base_solves: 0,
        }
    }

    fn tau(&self) -> f64 {
        self.grid.tau()
    }

    pub fn state(&self, j: usize) -> &BaseState {
        &self.states[j].0
    }

    /// State j as a state to start other solves from (with its residuals measured, see
    /// [`FixedMesh::with_residuals`]).
    pub fn exported(&mut self, j: usize) -> BaseState {
        self.fixed.with_residuals(&self.states[j].0)
    }

    /// The chord solve at Δ from the secant through the two states `order[..2]` on the
    /// chain's mesh, or from the nearest one scaled by the ratio of depths.
    fn chord(&mut self, order: &[usize], delta: f64) -> Option<BaseState> {
        let on: Vec<&BaseState> = order
            .iter()
            .take(2)
            .map(|&i| &self.states[i].0)
            .take_while(|s| self.fixed.holds(s))
            .collect();
        let (y, force) = match on[..] {
            [b, a] if a.delta != b.delta => {
                let w = (delta - a.delta) / (b.delta - a.delta);
                let y = a
                    .sol
                    .y
                    .iter()
                    .zip(&b.sol.y)
                    .map(|(p, q)| p + w * (q - p))
                    .collect();
                (y, a.force + w * (b.force - a.force))
            }
            [b, ..] => {
                let ratio = delta / b.delta;
                let mut y = b.sol.y.clone();
                for c in y.chunks_mut(5) {
                    c[IZ] *= ratio;
                    c[ITH] *= ratio;
                    c[IM] *= ratio;
                }
                (y, b.force * ratio)
            }
            [] => return None,
        };
        self.fixed.solve(delta, y, force)
    }

    /// The index of the state at depth Δ: solved on the shared mesh from the nearest state;
    /// where Newton's method fails there (a step far from every state), refined from the
    /// nearest state, through intermediate depths (halving the step, up to 6 times) if need be.
    pub fn at(&mut self, delta: f64) -> Result<usize, TheoryError> {
        if let Some(j) = self
            .states
            .iter()
            .position(|s| (s.0.delta - delta).abs() <= 1e-15 * delta)
        {
            return Ok(j);
        }
        let near = self
            .states
            .iter()
            .min_by(|a, b| {
                (a.0.delta - delta)
                    .abs()
                    .total_cmp(&(b.0.delta - delta).abs())
            })
            .map(|s| s.0.clone())
            .ok_or_else(|| TheoryError::NotApplicable("no base state".into()))?;
        // The secant through the two nearest states (on the shared mesh) first.
        let mut order: Vec<usize> = (0..self.states.len()).collect();
        order.sort_by(|&a, &b| {
            (self.states[a].0.delta - delta)
                .abs()
                .total_cmp(&(self.states[b].0.delta - delta).abs())
        });
        let mut b = self.chord(&order, delta);
        if b.is_none() {
            b = match order[..] {
                [i, j, ..] => base::solve_fixed_secant(&self.states[j].0, &self.states[i].0, delta),
                _ => None,
            };
        }
        let mut from = near.clone();
        for _ in 0..6 {
            if b.is_some() {
                break;
            }
            b = base::solve_fixed(&from, delta)
                .or_else(|| base::solve_from(&from, from.tau, delta, BASE_TOL));
            if b.is_some() {
                break;
            }
            // Halve the step: a state between, then try again from it.
            let mid = 0.5 * (from.delta + delta);
            match base::solve_from(&from, from.tau, mid, BASE_TOL) {
                Some(m) => from = m,
                None => break,
            }
        }
        self.base_solves += 1;
        let b = b.ok_or_else(|| {
            TheoryError::NotApplicable(format!(
                "no axisymmetric base state at tau = {}, Delta = {delta} (from the {}-node state at Delta = {})",
                self.tau(),
                near.sol_nodes(),
                near.delta
            ))
        })?;
        self.states.push((b, vec![]));
        Ok(self.states.len() - 1)
    }

    /// λ(Δ_j, m).
    pub fn lambda(&mut self, j: usize, m: f64) -> Result<f64, TheoryError> {
        // A wavenumber equal to a computed one up to rounding (a parabola's vertex at its
        // middle point) is that one: its eigenvalue would be the shift, J₀ + σJ₁ singular.
        if let Some(v) = self.states[j]
            .1
            .iter()
            .find(|p| (p.0 - m).abs() <= 1e-12 * m)
        {
            return Ok(v.1);
        }
        // Follow the branch from the nearest point computed (in Δ and m).
        let dj = self.states[j].0.delta;
        let near = self.modes.iter().min_by(|a, b| {
            let dist = |p: &(usize, f64, banded::BandedEigen)| {
                10.0 * (self.states[p.0].0.delta / dj - 1.0).abs() + (p.1 / m - 1.0).abs()
            };
            dist(a).total_cmp(&dist(b))
        });
        let shift = self.predicted_lambda(j, m);
        let start = near.map(|p| banded::Start {
            s: &p.2.s,
            y: &p.2.y,
            shift: shift.unwrap_or(p.2.lambda),
        });
        let e = banded::eigen(&self.grid, &self.states[j].0, m, start);
        let e = e.ok_or_else(|| {
            TheoryError::NotApplicable(format!(
                "no neutral mode found for m = {m} at tau = {}: the eigenvalue nearest zero at Delta = {} did not settle \
                 ({} eigenvalue and {} base-state solves so far, {} mode nodes)",
                self.tau(),
                self.states[j].0.delta,
                self.eigen_solves,
                self.base_solves,
                self.grid.nodes(m).len()
            ))
        })?;
        self.eigen_solves += 1;
        self.states[j].1.push((m, e.lambda));
        let l = e.lambda;
        self.modes.push((j, m, e));
        Ok(l)
    }

    /// A prediction of λ(Δ_j, m), the shift of the inverse iteration (a shift nearer the
    /// eigenvalue takes fewer steps): extrapolated linearly in Δ from the two computed points
    /// of that m (to 1e-3 relative) at the depths nearest Δ_j; else interpolated in m through
    /// the (up to three) points of state j nearest m; `None` with fewer than two such points.
    fn predicted_lambda(&self, j: usize, m: f64) -> Option<f64> {
        let delta = self.states[j].0.delta;
        let mut same: Vec<(f64, f64)> = self
            .modes
            .iter()
            .filter(|p| (p.1 / m - 1.0).abs() <= 1e-3)
            .map(|p| (self.states[p.0].0.delta, p.2.lambda))
            .collect();
        same.sort_by(|a, b| (a.0 - delta).abs().total_cmp(&(b.0 - delta).abs()));
        let v = match (same.first(), same.iter().find(|q| q.0 != same[0].0)) {
            (Some(a), Some(b)) => a.1 + (b.1 - a.1) / (b.0 - a.0) * (delta - a.0),
            _ => {
                let mut here = self.states[j].1.clone();
                here.sort_by(|a, b| (a.0 - m).abs().total_cmp(&(b.0 - m).abs()));
                here.truncate(3);
                if here.len() < 2 {
                    return None;
                }
                // Lagrange's form through the points (m_k, λ_k).
                (0..here.len())
                    .map(|k| {
                        let w: f64 = (0..here.len())
                            .filter(|&q| q != k)
                            .map(|q| (m - here[q].0) / (here[k].0 - here[q].0))
                            .product();
                        w * here[k].1
                    })
                    .sum()
            }
        };
        v.is_finite().then_some(v)
    }

    /// min over real m ≥ 2 of λ(Δ_j, m), from m0 with the initial spacing h: three points,
    /// shifted until they bracket the minimum, then the parabola's vertex, re-centred until
    /// it lies within the middle spacing. Returns (m*, λ*) (λ* the parabola's value).
    pub fn min_over_m(&mut self, j: usize, m0: f64, h0: f64) -> Result<(f64, f64), TheoryError> {
        let mut h = h0;
        let mut c = m0.max(2.0 + h);
        for _ in 0..60 {
            let (a, b) = (c - h, c + h);
            let (fa, fc, fb) = (self.lambda(j, a)?, self.lambda(j, c)?, self.lambda(j, b)?);
            if fa < fc && fa <= fb {
                if a <= 2.0 + 1e-12 {
                    return Ok((2.0, fa));
                }
                c = (c - h).max(2.0 + h);
                continue;
            }
            if fb < fc {
                c += h;
                continue;
            }
            // Bracketed: vertex of the parabola through (c − h, c, c + h).
            let d1 = 0.5 * (fb - fa) / h;
            let d2 = (fa - 2.0 * fc + fb) / (h * h);
            let x = c - d1 / d2;
            let v = fc - 0.5 * d1 * d1 / d2;
            if (x - c).abs() <= 0.5 * h {
                return Ok((x, v));
            }
            c = x.max(2.0 + h);
            h = (0.5 * h).max(1e-3 * c);
        }
        Err(TheoryError::NotApplicable(format!(
            "the minimum over m of the eigenvalue at tau = {}, Delta = {} was not bracketed in 60 steps",
            self.tau(),
            self.states[j].0.delta
        )))
    }

    /// The zero in Δ of `g(chain, state)` by the secant method from the depth d0 and the
    /// second point `second`. Returns the zero, its state and the slope of the last secant.
    fn secant<G>(
        &mut self,
        d0: f64,
        second: Second,
        mut g: G,
    ) -> Result<(f64, usize, f64), TheoryError>
    where
        G: FnMut(&mut Chain, usize) -> Result<f64, TheoryError>,
    {
        let mut j0 = self.at(d0)?;
        let mut g0 = g(self, j0)?;
        let d1 = match second {
            Second::Depth(d1) => d1,
            Second::Slope(slope) => {
                // A Newton step with the predicted slope, within the old second point's
                // distance (0.2 %) and at least 1e-7 relative (a secant slope to ~1e-6).
                let step = -g0 / slope;
                let step = if step.is_finite() { step } else { 2e-3 * d0 };
                let step = step.clamp(-2e-3 * d0, 2e-3 * d0);
                d0 + if step.abs() < 1e-7 * d0 {
                    1e-7 * d0 * step.signum()
                } else {
                    step
                }
            }
        };
        let mut j1 = self.at(d1)?;
        let mut g1 = g(self, j1)?;
        for _ in 0..60 {
            let (x0, x1) = (self.state(j0).delta, self.state(j1).delta);
            let slope = (g1 - g0) / (x1 - x0);
            let mut x2 = x1 - g1 / slope;
            if !x2.is_finite() {
                break;
            }
            // Keep the step within 3 times the previous distance and 15 % (no wild jumps).
            let lim = (3.0 * (x1 - x0).abs()).max(1e-3 * x1).min(0.15 * x1);
            x2 = x2.clamp(x1 - lim, x1 + lim);
            if (x2 - x1).abs() <= DELTA_TOL * x1 {
                return Ok((x1, j1, slope));
            }
            let j2 = self.at(x2)?;
            let g2 = g(self, j2)?;
            (j0, g0, j1, g1) = (j1, g1, j2, g2);
            if g2 == 0.0 {
                return Ok((x2, j2, slope));
            }
        }
        Err(TheoryError::NotApplicable(format!(
            "the secant iteration in Delta did not converge at tau = {} (last Delta = {}, {} eigenvalue and {} base-state solves)",
            self.tau(),
            self.state(j1).delta,
            self.eigen_solves,
            self.base_solves
        )))
    }

    /// Δ_n(m) by the secant method from d0 (and 1.002 d0).
    pub fn neutral(&mut self, m: f64, d0: f64) -> Result<(f64, usize), TheoryError> {
        let (d, j, _) = self.secant(d0, Second::Depth(d0 * 1.002), |c, j| c.lambda(j, m))?;
        Ok((d, j))
    }

    /// Δ_n(m) by the secant method from the two states nearest d0 (no new state to start).
    pub fn neutral_near(&mut self, m: f64, d0: f64) -> Result<(f64, usize), TheoryError> {
        let mut d: Vec<f64> = self.states.iter().map(|s| s.0.delta).collect();
        d.sort_by(|a, b| (a - d0).abs().total_cmp(&(b - d0).abs()));
        if d.len() < 2 {
            return self.neutral(m, d0);
        }
        let (d, j, _) = self.secant(d[1], Second::Depth(d[0]), |c, j| c.lambda(j, m))?;
        Ok((d, j))
    }

    /// Δ_c,cont and m_c,cont by the secant method on Λ(Δ) from d0, the minimizer sought
    /// from m0, and dΛ/dΔ there (the last secant's slope). With `slope` (a prediction of
    /// dΛ/dΔ, from the previous τ of a continuation) the second depth is a Newton step from
    /// d0 and the minimizer is sought with the narrow spacing from the start (m0 is then a
    /// prediction to a fraction of it); without it the second depth is 1.002 d0 and the first
    /// spacing 4 times wider.
    pub fn continuous_minimum(
        &mut self,
        d0: f64,
        m0: f64,
        slope: Option<f64>,
    ) -> Result<(f64, f64, f64), TheoryError> {
        let mut mstar = m0;
        let mut first = slope.is_none();
        let second = slope.map_or(Second::Depth(d0 * 1.002), Second::Slope);
        let (d, _, slope) = self.secant(d0, second, |c, j| {
            let h = if first { 0.08 * mstar } else { 0.02 * mstar };
            first = false;
            let (m, v) = c.min_over_m(j, mstar, h.max(0.02))?;
            mstar = m;
            Ok(v)
        })?;
        Ok((d, mstar, slope))
    }
}

/// The second point of a secant iteration: a depth, or a predicted slope for a Newton step.
#[derive(Debug, Clone, Copy)]
enum Second {
    Depth(f64),
    Slope(f64),
}

/// The least σ_θθ of a state (nodal minimum refined on the interpolant between its
/// neighbours).
pub(crate) fn least_hoop(b: &BaseState) -> f64 {
    let x = &b.sol.x;
    let q: Vec<f64> = (0..x.len())
        .map(|i| base::stresses(b.force, x[i].exp(), &b.sol.y[i * 5..(i + 1) * 5]).1)
        .collect();
    let i = (1..x.len() - 1)
        .min_by(|&a, &c| q[a].total_cmp(&q[c]))
        .unwrap_or(1);
    let (lo, hi) = (x[i - 1], x[i + 1]);
    (0..=200)
        .map(|k| {
            let s = lo + (hi - lo) * k as f64 / 200.0;
            base::stresses(b.force, s.exp(), &b.y(s)).1
        })
        .fold(f64::INFINITY, f64::min)
}

/// The hoop-stress onset at the τ of `start` (a state refined at a depth near it): the
/// secant method on the least σ_θθ over states on `start`'s mesh.
pub(crate) fn hoop_onset_chain(start: BaseState) -> Result<(f64, BaseState, usize), TheoryError> {
    let d0 = start.delta;
    let mut chain = Chain {
        grid: ModeGrid::new(&start),
        fixed: FixedMesh::new(&start, BASE_TOL),
        states: vec![(start, vec![])],
        modes: vec![],
        eigen_solves: 0,
        base_solves: 0,
    };
    // The second point a tenth of the way to the membrane onset (the hoop onset lies below
    // it and approaches it like 1/τ; a fixed relative step would overshoot at large τ).
    let d1 = if d0 < super::DELTA_MEMBRANE {
        d0 + 0.1 * (super::DELTA_MEMBRANE - d0)
    } else {
        d0 * 0.999
    };
    let (d, j, _) = chain.secant(d0, Second::Depth(d1), |c, j| Ok(least_hoop(c.state(j))))?;
    let r = chain.exported(j);
    Ok((d, r, chain.base_solves))
}
