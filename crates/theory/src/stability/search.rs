//! Solving for neutral modes: the first one at a τ seeded by the dense method, the others by
//! continuation in m and τ; the minimum over m.

use super::base::{self, BaseState};
use super::chebyshev;
use super::mode::{self, NeutralProblem, IF, II, IW, N, NB};
use crate::TheoryError;
use shellindent_bvp::{solve, Guess, Options, Solution};

/// Residual tolerance of the coupled solves.
pub(crate) const TOL: f64 = 1e-8;

/// A neutral mode: the base state at Δ_n(m; τ) and the mode, as solved.
#[derive(Debug, Clone)]
pub struct NeutralSolution {
    pub tau: f64,
    /// The wavenumber (real: the equations are analytic in m).
    pub m: f64,
    /// Δ_n(m; τ).
    pub delta: f64,
    /// The indentation force at Δ_n.
    pub force: f64,
    pub(crate) sol: Solution,
}

impl NeutralSolution {
    /// The solver's statistics.
    pub fn stats(&self) -> &shellindent_bvp::Stats {
        &self.sol.stats
    }
    /// The largest relative residual of the mode in the linear equations written in ρ
    /// (see [`mode::residual_in_rho`]).
    pub fn linear_residual(&self) -> f64 {
        mode::residual_in_rho(&self.sol, self.tau, self.m, self.force)
    }
    /// The base state part, as a [`BaseState`] (on the same mesh).
    pub fn base(&self) -> BaseState {
        let n = N;
        let x = self.sol.x.clone();
        let pick = |v: &[f64]| -> Vec<f64> { v.chunks(n).flat_map(|c| c[..NB].to_vec()).collect() };
        let y = pick(&self.sol.y);
        let yp = pick(&self.sol.yp);
        let interp = shellindent_bvp::Interpolant::new(x.clone(), y.clone(), yp.clone(), NB);
        let mut sol = self.sol.clone();
        sol.x = x;
        sol.y = y;
        sol.yp = yp;
        sol.p = vec![self.force];
        sol.interpolant = interp;
        BaseState {
            tau: self.tau,
            delta: self.delta,
            force: self.force,
            sol,
        }
    }
    /// ρ and w(ρ) at the mesh nodes (normalized by ∫ w² d(ln ρ) = 1).
    pub fn mode_profile(&self) -> (Vec<f64>, Vec<f64>) {
        (
            self.sol.x.iter().map(|s| s.exp()).collect(),
            self.sol.component(IW),
        )
    }
}

/// One coupled solve from a guess; the error carries the solver's statistics.
fn coupled(tau: f64, m: f64, guess: Guess) -> Result<NeutralSolution, TheoryError> {
    let rho_inf = guess.x.last().map(|s| s.exp()).unwrap_or(1.0);
    let problem = NeutralProblem {
        tau,
        m,
        s0: base::core_radius(tau).ln(),
        rho_inf,
    };
    let opt = Options {
        tol: TOL,
        max_nodes: 40_000,
        ..Default::default()
    };
    let sol = solve(&problem, guess, &opt)?;
    let ok =
        sol.converged() && sol.p.iter().all(|v| v.is_finite()) && sol.p[0] > 0.0 && sol.p[1] > 0.0;
    if !ok {
        return Err(TheoryError::not_converged(
            format!("the neutral mode m = {m} at tau = {tau}"),
            &sol,
        ));
    }
    Ok(NeutralSolution {
        tau,
        m,
        delta: sol.p[1],
        force: sol.p[0],
        sol,
    })
}

/// The mesh for (τ, Δ): the previous solution's mesh (coarsened), cut or extended to the
/// core radius and truncation radius of the new τ, Δ.
fn mesh_for(prev: &Solution, tau: f64, delta: f64) -> Vec<f64> {
    let s0 = base::core_radius(tau).ln();
    let rinf = base::rho_inf(tau, delta);
    let mut x = prev.coarsened_mesh(TOL);
    x.retain(|&s| s > s0 && s < rinf.ln());
    let mut xs = vec![s0];
    let mut t = s0 + 0.25;
    while t < x.first().copied().unwrap_or(rinf.ln()) - 0.25 {
        xs.push(t);
        t += 0.25;
    }
    xs.extend(x);
    let step = 0.25 / base::slowest_decay_rate(tau).max(1.0);
    let mut last = *xs.last().unwrap_or(&s0);
    while last.exp() + step < rinf {
        last = (last.exp() + step).ln();
        xs.push(last);
    }
    xs.push(rinf.ln());
    xs.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    xs
}

/// The neutral mode at (τ, m) from a neighbouring one (other m or τ).
pub fn neutral_from(
    prev: &NeutralSolution,
    tau: f64,
    m: f64,
) -> Result<NeutralSolution, TheoryError> {
    let x = mesh_for(&prev.sol, tau, prev.delta);
    let (pa, pb) = prev.sol.interpolant.domain();
    let guess = Guess::from_fn(x, vec![prev.force, prev.delta], |s| {
        let mut y = prev.sol.eval(s.clamp(pa, pb));
        if s > pb {
            y[..NB].iter_mut().for_each(|v| *v = 0.0);
        }
        y
    });
    coupled(tau, m, guess)
}

/// Barycentric interpolation on Chebyshev points of the second kind.
fn bary(x: &[f64], v: &[f64], t: f64) -> f64 {
    let n = x.len();
    let (mut num, mut den) = (0.0, 0.0);
    for j in 0..n {
        let d = t - x[j];
        if d == 0.0 {
            return v[j];
        }
        let w = if j % 2 == 0 { 1.0 } else { -1.0 } * if j == 0 || j == n - 1 { 0.5 } else { 1.0 };
        num += w / d * v[j];
        den += w / d;
    }
    num / den
}

/// The first neutral mode at τ for wavenumber m, seeded by the dense method at the base
/// state `b` (whose Δ is the first guess of Δ_n).
pub fn neutral_seeded(b: &BaseState, m: f64, perturb: f64) -> Result<NeutralSolution, TheoryError> {
    let tau = b.tau;
    let what = || format!("the dense seed of the neutral mode m = {m} at tau = {tau}");
    let (dn, bn, _) = chebyshev::dense_neutral(b, m, super::DENSE_N, 1.01)
        .ok_or_else(|| TheoryError::NotApplicable(format!("{} did not converge", what())))?;
    let e = chebyshev::dense_eigen(&bn, m, super::DENSE_N)
        .ok_or_else(|| TheoryError::NotApplicable(format!("{}: no eigenvalue", what())))?;
    let np = e.s.len();
    let (sa, sb) = (e.s[np - 1], e.s[0]);
    let h = 0.5 * (sb - sa);
    // Derivatives of w and f̂ = m²f on the Chebyshev grid.
    let (xc, d1) = cheb_d(np - 1);
    let d1: Vec<f64> = d1.iter().map(|v| v / h).collect();
    let apply = |v: &[f64]| -> Vec<f64> {
        (0..np)
            .map(|i| (0..np).map(|j| d1[i * np + j] * v[j]).sum())
            .collect()
    };
    let w0 = e.w.clone();
    let w1 = apply(&w0);
    let w2 = apply(&w1);
    let w3 = apply(&w2);
    let fh: Vec<f64> = e.f.iter().map(|v| v * m * m).collect();
    let f1 = apply(&fh);
    let f2 = apply(&f1);
    let f3 = apply(&f2);
    // Normalize ∫ w² ds = 1 (Clenshaw–Curtis would do; the trapezoid rule on the nodes is
    // enough for a guess).
    let mut int = 0.0;
    for i in 0..np - 1 {
        int += 0.5 * (w0[i] * w0[i] + w0[i + 1] * w0[i + 1]) * (e.s[i] - e.s[i + 1]);
    }
    let sc = 1.0 / int.sqrt();
    let fields = [w0, w1, w2, w3, fh, f1, f2, f3];
    let at = |t: f64| -> [f64; 8] {
        let xt = ((t - sa) / h - 1.0).clamp(-1.0, 1.0);
        let mut out = [0.0; 8];
        for (k, fv) in fields.iter().enumerate() {
            let p = (k % 4) as i32;
            out[k] = sc * bary(&xc, fv, xt) / m.powi(p);
        }
        out
    };
    let mut x = bn.sol.x.clone();
    let nw = 200;
    for i in 0..=nw {
        x.push(sa + (sb - sa) * i as f64 / nw as f64);
    }
    x.sort_by(f64::total_cmp);
    x.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let (ba, bb) = bn.sol.interpolant.domain();
    let mut cum = 0.0;
    let mut prev: Option<(f64, f64)> = None;
    let guess = Guess::from_fn(x, vec![bn.force * perturb, dn * perturb], |s| {
        let mut y = vec![0.0; N];
        y[..NB].copy_from_slice(&bn.y(s.clamp(ba, bb)));
        let v = if s < sa {
            let e0 = at(sa);
            let f = (m * (s - sa)).exp();
            e0.map(|q| q * f)
        } else if s > sb {
            let e0 = at(sb);
            let f = (-m * (s - sb)).exp();
            e0.map(|q| q * f)
        } else {
            at(s)
        };
        y[IW..II].copy_from_slice(&v);
        if let Some((ps, pw)) = prev {
            cum += 0.5 * (pw * pw + v[0] * v[0]) * (s - ps);
        }
        prev = Some((s, v[0]));
        y[II] = cum;
        y
    });
    let _ = IF;
    coupled(tau, m, guess)
}

fn cheb_d(n: usize) -> (Vec<f64>, Vec<f64>) {
    chebyshev::cheb_pub(n)
}
