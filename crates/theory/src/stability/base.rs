//! The axisymmetric state about which the modes are perturbed: the formulation of
//! [`crate::bending`] (SI eqs. (fvk1:p>0), (fvk2:p>0) in s = ln ρ, unknowns
//! `y = (Z, θ, M, p̃, d̃)`, the point-load core and the membrane far field), repeated here as
//! functions so that the coupled neutral-mode problem ([`super::mode`]) can carry it on its
//! own mesh and so that a base state at a new τ or Δ can start from the previous one's
//! refined mesh (the bending module restarts every continuation step from its initial mesh,
//! which costs tens of refinement rounds at τ ≳ 10³). A test checks F(Δ) against
//! [`crate::bending::BendingShell::solve_depth`].

use shellindent_bvp::{solve, BvpProblem, Guess, Method, Options, Solution};
use std::f64::consts::PI;

pub const IZ: usize = 0;
pub(crate) const ITH: usize = 1;
pub(crate) const IM: usize = 2;
pub(crate) const IP: usize = 3;
pub(crate) const ID: usize = 4;

/// `φ(ρ) = (1 − e^{−ρ²})/ρ²` (see [`crate::bending`]).
pub(crate) fn phi(rho: f64) -> f64 {
    let u = rho * rho;
    if u < 1e-300 {
        1.0
    } else {
        -(-u).exp_m1() / u
    }
}

/// `β = dφ/d(ln ρ)`.
pub(crate) fn beta(rho: f64) -> f64 {
    let u = rho * rho;
    if u < 1e-4 {
        -u + 2.0 * u * u / 3.0 - u * u * u / 4.0
    } else {
        2.0 * (-u).exp() + 2.0 * (-u).exp_m1() / u
    }
}

/// The core radius ρ₀ = 1e-8 min(1, τ^(−3/2)) of [`crate::bending`].
pub(crate) fn core_radius(tau: f64) -> f64 {
    1e-8 * tau.powf(-1.5).min(1.0)
}

/// The slowest far-field decay rate of the base state (roots of `λ² + σλ + τ = 0`).
pub(crate) fn slowest_decay_rate(tau: f64) -> f64 {
    let sigma = (0.5 * tau * tau + 2.0 * tau).sqrt();
    let disc = 0.25 * sigma * sigma - tau;
    if disc > 0.0 {
        tau / (0.5 * sigma + disc.sqrt())
    } else {
        0.5 * sigma
    }
}

/// Truncation radius: the bending module's default for depth Δ.
pub(crate) fn rho_inf(tau: f64, delta: f64) -> f64 {
    2.0 * delta.sqrt() + 2.0 + 15.0 / slowest_decay_rate(tau)
}

/// The right-hand side of the base system at s, with a = F/2π.
pub(crate) fn rhs(tau: f64, a: f64, s: f64, y: &[f64], f: &mut [f64]) {
    let t2 = tau * tau;
    let r = s.exp();
    let u = r * r;
    let e = (-u).exp();
    let th = y[ITH];
    let pp = 0.5 - a * phi(r) + y[IP];
    f[IZ] = r * th;
    f[ITH] = r * y[IM] - th;
    f[IM] = -t2 * a * e - t2 * u * y[IP] + t2 * r * pp * th;
    f[IP] = y[ID];
    f[ID] = r * th - 0.5 * th * th - 2.0 * y[ID] - 4.0 * a * u * e;
}

/// `∂f/∂y` (into rows of length `ld`, columns 0..5) and `∂f/∂a` of the base system.
pub(crate) fn jacobian(
    tau: f64,
    a: f64,
    s: f64,
    y: &[f64],
    dfdy: &mut [f64],
    ld: usize,
) -> [f64; 5] {
    let t2 = tau * tau;
    let r = s.exp();
    let u = r * r;
    let e = (-u).exp();
    let th = y[ITH];
    let ph = phi(r);
    let pp = 0.5 - a * ph + y[IP];
    dfdy[IZ * ld + ITH] = r;
    dfdy[ITH * ld + IM] = r;
    dfdy[ITH * ld + ITH] = -1.0;
    dfdy[IM * ld + IP] = t2 * (r * th - u);
    dfdy[IM * ld + ITH] = t2 * r * pp;
    dfdy[IP * ld + ID] = 1.0;
    dfdy[ID * ld + ITH] = r - th;
    dfdy[ID * ld + ID] = -2.0;
    [0.0, 0.0, -t2 * e - t2 * r * th * ph, 0.0, -4.0 * u * e]
}

/// The six boundary residuals of the base state (core at s₀, far field at ρ∞).
#[allow(clippy::too_many_arguments)]
pub(crate) fn bc(
    tau: f64,
    s0: f64,
    b: f64,
    force: f64,
    delta: f64,
    ya: &[f64],
    yb: &[f64],
    g: &mut [f64],
) {
    let a = force / (2.0 * PI);
    let c = tau * tau * a;
    let r0 = s0.exp();
    g[0] = ya[IZ] + delta - 0.25 * r0 * r0 * (ya[IM] + c);
    g[1] = ya[ITH] - 0.5 * r0 * (ya[IM] + 0.5 * c);
    g[2] = ya[ID] - a * beta(r0) - 0.25 * r0 * ya[ITH] - c * r0 * r0 / 32.0;
    let u = b * b;
    let e = (-u).exp();
    let t = 0.5 - a / u;
    let sigma = (tau * tau * t + 2.0 * tau).max(0.0).sqrt();
    let psi = b * yb[IP] + a * e / b;
    let chi = yb[IP] + yb[ID] - a * e * (2.0 + 1.0 / u);
    g[3] = yb[IZ] - (2.0 * yb[IP] + yb[ID] - 2.0 * a * e);
    g[4] = (yb[ITH] + tau * psi + sigma * chi) / (1.0 + tau);
    g[5] = (yb[IM] - tau * sigma * psi - tau * (tau * t + 1.0) * chi) / (1.0 + tau * tau);
}

/// σ_rr = P, σ_θθ = Q at ρ from the base variables.
pub(crate) fn stresses(force: f64, rho: f64, y: &[f64]) -> (f64, f64) {
    let a = force / (2.0 * PI);
    let p = 0.5 - a * phi(rho) + y[IP];
    (p, p + y[ID] - a * beta(rho))
}

/// The base state at prescribed Δ; the unknown parameter is F.
pub(crate) struct BaseProblem {
    pub tau: f64,
    pub delta: f64,
    pub s0: f64,
    pub rho_inf: f64,
}

impl BvpProblem for BaseProblem {
    fn dimension(&self) -> usize {
        5
    }
    fn parameters(&self) -> usize {
        1
    }
    fn rhs(&self, s: f64, y: &[f64], p: &[f64], f: &mut [f64]) {
        rhs(self.tau, p[0] / (2.0 * PI), s, y, f);
    }
    fn rhs_jacobian(
        &self,
        s: f64,
        y: &[f64],
        p: &[f64],
        dfdy: &mut [f64],
        dfdp: &mut [f64],
    ) -> bool {
        dfdy.iter_mut().for_each(|v| *v = 0.0);
        let da = jacobian(self.tau, p[0] / (2.0 * PI), s, y, dfdy, 5);
        for i in 0..5 {
            dfdp[i] = da[i] / (2.0 * PI);
        }
        true
    }
    fn bc(&self, ya: &[f64], yb: &[f64], p: &[f64], g: &mut [f64]) {
        bc(self.tau, self.s0, self.rho_inf, p[0], self.delta, ya, yb, g);
    }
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

/// The discretization of the base-state solves by continuation (sixth order: at τ = 52.5
/// a tolerance of 1e-8 takes a quarter of the nodes of the fourth-order method).
pub(crate) const BASE_METHOD: Method = Method::Mirk6;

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
    let problem = BaseProblem {
        tau,
        delta,
        s0,
        rho_inf: rinf,
    };
    let opt = Options {
        tol,
        max_nodes: 60_000,
        method: BASE_METHOD,
        ..Default::default()
    };
    let sol = solve(&problem, guess, &opt).ok()?;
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
        let pt = p - 0.5 + a * phi(rho);
        let dt = q - p + a * beta(rho);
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
    let problem = BaseProblem {
        tau,
        delta,
        s0,
        rho_inf: b.rho_inf,
    };
    let guess = Guess::from_fn(x, vec![b.force], interp);
    let opt = Options {
        tol,
        max_nodes: 60_000,
        ..Default::default()
    };
    let sol = solve(&problem, guess, &opt).ok()?;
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
    let (s0, sb) = prev.sol.interpolant.domain();
    let problem = BaseProblem {
        tau: prev.tau,
        delta,
        s0,
        rho_inf: sb.exp(),
    };
    let opt = Options {
        tol: 1e-9,
        fixed_mesh: true,
        method: prev.sol.method,
        ..Default::default()
    };
    let sol = solve(&problem, guess, &opt).ok()?;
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
