//! The axisymmetric state about which the modes are perturbed: the formulation of
//! [`crate::bending`] (SI eqs. (fvk1:p>0), (fvk2:p>0) in s = ln ρ, unknowns
//! `y = (Z, θ, M, p̃, d̃)`, the point-load core and the membrane far field): its equations,
//! boundary conditions and stresses are the bending model's own
//! ([`crate::bending::equations`], one source), solved here from the previous state's
//! refined mesh so that a base state at a new τ or Δ costs a few Newton steps (the bending
//! module restarts every continuation step from its initial mesh, which costs tens of
//! refinement rounds at τ ≳ 10³), and carried on one mesh by the coupled neutral-mode
//! problem ([`super::mode`]). A test checks F(Δ) against
//! [`crate::bending::BendingShell::solve_depth`].

use shellindent_bvp::{solve, Guess, Method, Options, Solution};
use std::f64::consts::PI;

use crate::bending::equations;
pub(crate) use crate::bending::equations::IZ;
pub(crate) use crate::bending::equations::{
    core_radius, slowest_decay_rate, ShellProblem as BaseProblemEq, ID, IM, IP, ITH,
};
use crate::model::Control;

/// Truncation radius: the bending module's default for depth Δ.
pub(crate) fn rho_inf(tau: f64, delta: f64) -> f64 {
    equations::default_rho_inf(tau, delta)
}

/// σ_rr = P, σ_θθ = Q at ρ from the base variables `(Z, θ, M, p̃, d̃)`.
pub(crate) fn stresses(force: f64, rho: f64, y: &[f64]) -> (f64, f64) {
    let (p, d) = equations::stresses(force, rho, y[IP], y[ID]);
    (p, p + d)
}

/// The bending model's boundary-value problem at prescribed Δ on `[s0, ln ρ∞]` (the
/// unknown parameter is F), its moment variable in units of `m_scale`.
pub(crate) fn base_problem(
    tau: f64,
    delta: f64,
    s0: f64,
    rho_inf: f64,
    m_scale: f64,
) -> BaseProblemEq {
    BaseProblemEq {
        tau,
        s0,
        rho_inf,
        control: Control::Depth(delta),
        m_scale,
    }
}

/// Solve the base state at (τ, Δ) on `[s0, ln ρ∞]` from `guess` (in the bending model's
/// variables) with the moment scaled by [`equations::moment_scale`], and return the solution
/// in the bending model's variables (M = τ² M̂ at the nodes, in the derivatives and the
/// interpolant). `None` when the solver stops with an error.
fn solve_scaled(
    tau: f64,
    delta: f64,
    s0: f64,
    rho_inf: f64,
    mut guess: Guess,
    opt: &Options,
) -> Option<Solution> {
    let ms = equations::moment_scale(tau);
    let n = 5;
    guess.y.chunks_mut(n).for_each(|c| c[IM] /= ms);
    let problem = base_problem(tau, delta, s0, rho_inf, ms);
    let mut sol = solve(&problem, guess, opt).ok()?;
    sol.y.chunks_mut(n).for_each(|c| c[IM] *= ms);
    sol.yp.chunks_mut(n).for_each(|c| c[IM] *= ms);
    // The cubic Hermite interpolant of the fourth-order method is rebuilt from the nodal
    // values and slopes (the sixth-order one has interior data that would need scaling too).
    if sol.method != shellindent_bvp::Method::Lobatto4 {
        return None;
    }
    sol.interpolant =
        shellindent_bvp::Interpolant::new(sol.x.clone(), sol.y.clone(), sol.yp.clone(), n);
    Some(sol)
}

/// A solved base state.
#[derive(Debug, Clone)]
pub struct BaseState {
    pub tau: f64,
    pub delta: f64,
    pub force: f64,
    pub(crate) sol: Solution,
}

impl BaseState {
    /// `(Z, θ, M, p̃, d̃)` at s (clamped to the domain).
    pub(crate) fn y(&self, s: f64) -> Vec<f64> {
        let (a, b) = self.sol.interpolant.domain();
        self.sol.eval(s.clamp(a, b))
    }
    /// `(Z, θ, M, p̃, d̃)` at the increasing points `ts` (each clamped to the domain),
    /// node-major: the values of [`BaseState::y`] at each, by one walk along the mesh.
    pub(crate) fn y_many(&self, ts: &[f64]) -> Vec<f64> {
        let (a, b) = self.sol.interpolant.domain();
        let t: Vec<f64> = ts.iter().map(|s| s.clamp(a, b)).collect();
        self.sol.interpolant.eval_many(&t)
    }
    /// The minimum of σ_θθ over the mesh nodes and its radius.
    pub fn min_hoop(&self) -> (f64, f64) {
        let n = 5;
        let mut best = (f64::INFINITY, 0.0);
        for (i, &s) in self.sol.x.iter().enumerate() {
            let r = s.exp();
            let (_, q) = stresses(self.force, r, &self.sol.y[i * n..(i + 1) * n]);
            if q < best.0 {
                best = (q, r);
            }
        }
        best
    }
}

/// The discretization of the base-state solves by continuation (the bending model's
/// fourth-order method; the sixth-order one takes a third of the nodes at τ = 52.5, but its
/// Newton iteration fails from the coarser guesses of the continuation in τ at τ ≳ 300).
pub(crate) const BASE_METHOD: Method = Method::Lobatto4;

/// Solve the base state at (τ, Δ) from a previous one (any τ, Δ): its fields on its own
/// (coarsened) mesh, Z, θ, M and F scaled by the ratio of depths. `None` when the solver fails.
pub fn solve_from(prev: &BaseState, tau: f64, delta: f64, tol: f64) -> Option<BaseState> {
    let ratio = delta / prev.delta;
    let s0 = core_radius(tau).ln();
    let rinf = rho_inf(tau, delta);
    let (pa, pb) = prev.sol.interpolant.domain();
    let mut x: Vec<f64> = prev.sol.coarsened_mesh(tol);
    x.retain(|&s| s > s0 && s < rinf.ln());
    // Extend towards a smaller core (larger τ) and a different far field.
    let mut head = Vec::new();
    let mut t = s0;
    while t < x[0] - 0.25 {
        head.push(t);
        t += 0.25;
    }
    if head.is_empty() || head[0] > s0 {
        head.insert(0, s0);
    }
    let mut xs: Vec<f64> = head.into_iter().chain(x).collect();
    let mut last = *xs.last().unwrap_or(&s0);
    let step = 0.25 / slowest_decay_rate(tau).max(1.0);
    while last.exp() + step < rinf {
        last = (last.exp() + step).ln();
        xs.push(last);
    }
    xs.push(rinf.ln());
    xs.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    let guess = Guess::from_fn(xs, vec![prev.force * ratio], |s| {
        if s > pb {
            return vec![0.0; 5];
        }
        let y = prev.sol.eval(s.max(pa));
        vec![ratio * y[IZ], ratio * y[ITH], ratio * y[IM], y[IP], y[ID]]
    });
    let opt = Options {
        tol,
        max_nodes: 60_000,
        method: BASE_METHOD,
        ..Default::default()
    };
    let sol = solve_scaled(tau, delta, s0, rinf, guess, &opt)?;
    if !sol.converged() || !sol.p[0].is_finite() || sol.p[0] <= 0.0 {
        return None;
    }
    Some(BaseState {
        tau,
        delta,
        force: sol.p[0],
        sol,
    })
}

/// A base state from the bending module's solution (its nodal profiles; M from the slope by
/// differences, θ' = (dθ/ds − ... ) only as a guess), polished by one solve of [`BaseProblem`].
pub(crate) fn from_bending(tau: f64, delta: f64, tol: f64) -> Option<BaseState> {
    use crate::model::Model;
    let shell = crate::bending::BendingShell::new(tau, 0.3)
        .ok()?
        .with_tol(tol.max(1e-6))
        .ok()?;
    let b = shell.solve_depth(delta, None).ok()?;
    let pr = &b.profile;
    // Nodes (skip ρ = 0): s, Z, θ, and M = (dθ/ds + θ)/ρ by centred differences in s.
    let s: Vec<f64> = pr.rho[1..].iter().map(|r| r.ln()).collect();
    let th = &pr.slope[1..];
    let k: usize = s.len();
    let a = b.force / (2.0 * PI);
    let mut rows = Vec::with_capacity(k);
    for i in 0..k {
        let (l, r) = (i.saturating_sub(1), (i + 1).min(k - 1));
        let dth = (th[r] - th[l]) / (s[r] - s[l]);
        let rho = s[i].exp();
        let m = (dth + th[i]) / rho;
        let p = pr.sigma_rr[i + 1];
        let q = pr.sigma_tt[i + 1];
        let pt = p - 0.5 + a * equations::phi(rho);
        let dt = q - p + a * equations::beta(rho);
        rows.push([pr.z[i + 1], th[i], m, pt, dt]);
    }
    let x = s.clone();
    let interp = |t: f64| {
        let j = s.partition_point(|&v| v <= t).clamp(1, k - 1);
        let w = ((t - s[j - 1]) / (s[j] - s[j - 1])).clamp(0.0, 1.0);
        (0..5)
            .map(|c| rows[j - 1][c] * (1.0 - w) + rows[j][c] * w)
            .collect::<Vec<f64>>()
    };
    let s0 = core_radius(tau).ln();
    let guess = Guess::from_fn(x, vec![b.force], interp);
    let opt = Options {
        tol,
        max_nodes: 60_000,
        method: BASE_METHOD,
        ..Default::default()
    };
    let sol = solve_scaled(tau, delta, s0, b.rho_inf, guess, &opt)?;
    if !sol.converged() {
        return None;
    }
    Some(BaseState {
        tau,
        delta,
        force: sol.p[0],
        sol,
    })
}

impl BaseState {
    /// Nodes of the solver's mesh.
    pub fn sol_nodes(&self) -> usize {
        self.sol.x.len()
    }
}

/// As [`solve_fixed`], from the secant through two states `a`, `b` of one τ on one mesh
/// (the nodal values and F extrapolated linearly in Δ: an error O(δΔ²) instead of the
/// O(δΔ) of a scaled state, so Newton's method takes one or two steps). `None` when the
/// meshes differ or Newton's method fails.
pub fn solve_fixed_secant(a: &BaseState, b: &BaseState, delta: f64) -> Option<BaseState> {
    if a.sol.x != b.sol.x || a.delta == b.delta {
        return None;
    }
    let w = (delta - a.delta) / (b.delta - a.delta);
    let lerp = |u: &[f64], v: &[f64]| -> Vec<f64> {
        u.iter().zip(v).map(|(p, q)| p + w * (q - p)).collect()
    };
    let guess = Guess {
        x: b.sol.x.clone(),
        y: lerp(&a.sol.y, &b.sol.y),
        p: lerp(&a.sol.p, &b.sol.p),
    };
    fixed_from_guess(b, delta, guess)
}

/// Solve the base state at a new depth Δ (same τ) on `prev`'s mesh, without refinement:
/// every state of one τ solved this way shares one discretization, so quantities computed
/// from them are smooth in Δ. `None` when Newton's method fails.
pub fn solve_fixed(prev: &BaseState, delta: f64) -> Option<BaseState> {
    let ratio = delta / prev.delta;
    let x = prev.sol.x.clone();
    let guess = Guess::from_fn(x, vec![prev.force * ratio], |s| {
        let y = prev.sol.eval(s);
        vec![ratio * y[IZ], ratio * y[ITH], ratio * y[IM], y[IP], y[ID]]
    });
    fixed_from_guess(prev, delta, guess)
}

/// The state at Δ on `prev`'s mesh from `guess` (Newton's method without refinement).
fn fixed_from_guess(prev: &BaseState, delta: f64, guess: Guess) -> Option<BaseState> {
    let (s0, sb) = prev.sol.interpolant.domain();

    // The adaptive solves' tolerance at every τ. (Session 3 relaxed it ∝ τ above 10³, where
    // Newton's test on the residual scaled like τ² stalled at round-off; with the moment
    // scaled by τ² (`equations::moment_scale`) it no longer does: without the relaxation
    // Δ_c at τ = 10⁴ and 10⁵ moved by 4e-16 and 8e-15, the hoop onset at 10⁵ by 2e-14.)
    let opt = Options {
        tol: super::continuation::BASE_TOL,
        fixed_mesh: true,
        method: prev.sol.method,
        ..Default::default()
    };
    let sol = solve_scaled(prev.tau, delta, s0, sb.exp(), guess, &opt)?;
    if !sol.converged() || !sol.p[0].is_finite() || sol.p[0] <= 0.0 {
        return None;
    }
    Some(BaseState {
        tau: prev.tau,
        delta,
        force: sol.p[0],
        sol,
    })
}
