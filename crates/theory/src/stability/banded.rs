//! The production discretization of the mode equations: fourth-order Lobatto IIIA
//! (Simpson) collocation of the 8 first-order equations of [`super::mode`] on a graded mesh
//! in s = ln ρ, an almost-block-diagonal (banded) matrix factorized in O(N) by
//! `shellindent-bvp`'s elimination, and the eigenvalue of the discrete pencil nearest zero by
//! inverse iteration.
//!
//! # The discrete problem
//!
//! The mode equations `y' = M(s) y` (`y = (D^k w/m^k, D^k f̂/m^k)`, k = 0..3, module
//! documentation of [`super`]) get the device term `λ τ²ρ²ρ_r² w` on the right of the
//! w-equation (`L₄w − τ²ρ²S[w] + τ²ρ²K[f] = λτ²ρ²ρ_r² w`, ρ_r the radius of least hoop
//! stress of the reference state: the same weight as the dense method of
//! [`super::chebyshev`]), so `M = M₀ + λM₁`, `M₁ = (τ²ρ²ρ_r²/m³) e₃e₀ᵀ`. On each interval
//! `[s_i, s_{i+1}]` (h) the Simpson collocation residual is
//!
//! ```text
//!   r_i = y_{i+1} − y_i − (h/6)(M_i y_i + 4 M_½ y_½ + M_{i+1} y_{i+1}),
//!   y_½ = (y_i + y_{i+1})/2 + (h/8)(M_i y_i − M_{i+1} y_{i+1}),
//! ```
//!
//! linear in (y_i, y_{i+1}); with the four pole and four far-field conditions of
//! [`super::mode`] at the window ends this is `J(λ) y = 0`. The neutral depth is where
//! `J(0) = J₀` is singular; the smooth function whose zero we find is the eigenvalue nearest
//! zero of the linear pencil `J₀ y = −λJ₁ y`, `J₁ = ∂J/∂λ at 0` (it vanishes exactly when J₀ is
//! singular, and tends to the eigenvalue of the continuous problem as h → 0). Each inverse
//! iteration step is one back-substitution with the O(N) factorization of J₀.
//!
//! # Window and mesh
//!
//! Outside the band where σ_θθ < 0 the mode decays at least like e^{−m|s − s_band|} (the
//! pole and far-field rates ±m of `L₄`), so the window is the band widened by K/m, K = 18,
//! on each side (the mode there is below e^{−18} of its peak, and λ moves by O(e^{−36}); at the window ends the pole
//! and far-field conditions are exact where the window reaches ρ₀ or ρ∞, and otherwise only
//! pin an exponentially small mode). Inside it the equations also have the fast rates of
//! the tension boundary layers, `D ≈ τρ√P` (from `D⁴ ≈ τ²ρ²P D²`), `(τρm√|Q|)^{1/2}` and
//! `τ^{1/2}ρ` (curvature coupling): at τ = 10⁵ these are 10²× m. The mesh density is
//! `(m + τρ√|P| + (τρm√|Q|)^{1/2} + τ^{1/2}ρ)/c` per unit s (c = [`STEP`]), so every rate is
//! resolved (an unresolved fast rate is what a fixed 161-point Chebyshev grid on the same
//! window cannot do at τ ≳ 10³). The density is taken from the reference base state of the
//! τ and does not change with Δ, so λ(Δ) is smooth in Δ at fixed m.

use super::base::{self, BaseState};
use super::mode::{coefficients, far_conditions, mode_matrix, pole_conditions};
use shellindent_bvp::almost_block_diagonal::{BlockJacobian, Factorization};

const NM: usize = 8;

/// Mesh step in units of the inverse local rate (Simpson's error per step ∝ (h·rate)⁵).
pub const STEP: f64 = 0.7;

/// Widening of the compressive band, in units of 1/m, at τ ≤ 130 (see [`window_widening`]).
const K_WINDOW: f64 = 18.0;

/// The widening K(τ) = max(18, 30 (τ/10³)^{1/4}) of the band, in units of 1/m. The decay
/// e^{−m|s − s_band|} outside the band is the pole/far-field rate of `L₄`; at large τ the mode
/// is held instead by the hoop tension that rises quadratically beyond the band edge, over a
/// width that shrinks more slowly than 1/m. Measured Δ_n against K (reference state at Δ_n):
/// τ = 52.5, m = 10: K = 18…60 agree to 5e-11; τ = 10³, m = 47: K = 18 is 4.8e-7 high,
/// K = 30 within 6e-11 of K = 45, 60; τ = 10⁴, m = 209: K = 18, 30, 45, 60 give 2.5505050,
/// 2.5501139, 2.55010772, 2.55010772 (and with K = 18 Δ_n moved by 3e-3 with the reference
/// depth, the band being that of the reference).
pub(crate) fn window_widening(tau: f64) -> f64 {
    K_WINDOW.max(30.0 * (tau / 1e3).powf(0.25))
}

/// The mode mesh of one τ: the band, the window and the node density of a reference base
/// state (see the module documentation).
#[derive(Debug, Clone)]
pub struct ModeGrid {
    reference: BaseState,
    /// s-extent of σ_θθ < 0 at the reference state (a point when there is none).
    band: (f64, f64),
    /// ρ of least hoop stress at the reference (the eigenvalue weight).
    rho_r: f64,
    /// Mesh step factor (see [`STEP`]).
    pub step: f64,
    /// A radius at which the window is cut (the far-field conditions applied there), for
    /// the truncation study; `None`: the base state's ρ∞.
    pub truncation: Option<f64>,
    /// Widening of the band in units of 1/m (see [`K_WINDOW`]).
    pub k_window: f64,
}

impl ModeGrid {
    /// The grid of the reference state `b` (any depth at the τ of the problem).
    pub fn new(b: &BaseState) -> Self {
        let (_, rc) = b.min_hoop();
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for (i, &s) in b.sol.x.iter().enumerate() {
            let (_, q) = base::stresses(b.force, s.exp(), &b.sol.y[i * 5..(i + 1) * 5]);
            if q < 0.0 {
                lo = lo.min(s);
                hi = hi.max(s);
            }
        }
        if !lo.is_finite() {
            lo = rc.ln();
            hi = lo;
        }
        ModeGrid {
            reference: b.clone(),
            band: (lo, hi),
            rho_r: rc,
            step: STEP,
            truncation: None,
            k_window: window_widening(b.tau),
        }
    }

    pub fn tau(&self) -> f64 {
        self.reference.tau
    }

    /// The reference base state.
    pub fn reference(&self) -> &BaseState {
        &self.reference
    }

    /// The window [s_a, s_b] for wavenumber m.
    pub fn window(&self, m: f64) -> (f64, f64) {
        let (da, db) = self.reference.sol.interpolant.domain();
        let db = self.truncation.map_or(db, |r| r.ln().min(db));
        (
            (self.band.0 - self.k_window / m).max(da),
            (self.band.1 + self.k_window / m).min(db),
        )
    }

    /// The nodes for wavenumber m (graded by the local rates of the reference state).
    pub fn nodes(&self, m: f64) -> Vec<f64> {
        let b = &self.reference;
        let tau = b.tau;
        let (sa, sb) = self.window(m);
        let ns = 4000;
        let ds = (sb - sa) / ns as f64;
        let pts: Vec<f64> = (0..=ns).map(|k| sa + k as f64 * ds).collect();
        let ys = b.y_many(&pts);
        let dens = |k: usize| {
            let (s, y) = (pts[k], &ys[k * 5..(k + 1) * 5]);
            let r = s.exp();
            let (p, q) = base::stresses(b.force, r, y);
            (m + tau * r * p.abs().sqrt() + (tau * r * m * q.abs().sqrt()).sqrt() + tau.sqrt() * r)
                / self.step
        };
        let mut cum = vec![0.0; ns + 1];
        let mut prev = dens(0);
        for k in 1..=ns {
            let d = dens(k);
            cum[k] = cum[k - 1] + 0.5 * (prev + d) * ds;
            prev = d;
        }
        let nint = (cum[ns].ceil() as usize).max(48);
        let mut x = Vec::with_capacity(nint + 1);
        x.push(sa);
        let mut k = 0;
        for j in 1..nint {
            let target = cum[ns] * j as f64 / nint as f64;
            while cum[k + 1] < target {
                k += 1;
            }
            let t = (target - cum[k]) / (cum[k + 1] - cum[k]);
            x.push(sa + (k as f64 + t) * ds);
        }
        x.push(sb);
        x
    }
}

/// The eigenvalue nearest zero of the discrete pencil at one (Δ, m) and its mode.
#[derive(Debug, Clone)]
pub struct BandedEigen {
    pub lambda: f64,
    /// The nodes (s) and the state `y` there (node-major, 8 per node; max |w| = 1).
    pub s: Vec<f64>,
    pub y: Vec<f64>,
    /// Inverse iteration steps.
    pub iterations: usize,
}

/// `M(s)` (row-major 8×8) of the mode equations at s, the base values `y` there.
fn mode_matrix_at(force: f64, tau: f64, m: f64, s: f64, y: &[f64], out: &mut [f64; 64]) {
    mode_matrix(tau, m, s, &coefficients(force, s, y), out);
}

fn mul(a: &[f64; 64], b: &[f64; 64]) -> [f64; 64] {
    let mut c = [0.0; 64];
    for i in 0..NM {
        for k in 0..NM {
            let v = a[i * NM + k];
            if v != 0.0 {
                for j in 0..NM {
                    c[i * NM + j] += v * b[k * NM + j];
                }
            }
        }
    }
    c
}

/// The assembled pencil: J₀ factorized and the blocks of J₁.
struct Pencil {
    f: Factorization,
    /// ∂A_i, ∂C_i: their only non-zero entries, row 3 and column 0 (M₁ = μ e₃e₀ᵀ enters as
    /// M₁, M₁P and M_½M₁), as (row 3, column 0) of each interval.
    da: Vec<([f64; NM], [f64; NM])>,
    dc: Vec<([f64; NM], [f64; NM])>,
    nodes: usize,
}

/// Row 3 and column 0 of a row-major 8×8 block.
fn row3_col0(a: &[f64; 64]) -> ([f64; NM], [f64; NM]) {
    let mut row = [0.0; NM];
    let mut col = [0.0; NM];
    for k in 0..NM {
        row[k] = a[3 * NM + k];
        col[k] = a[k * NM];
    }
    (row, col)
}

fn assemble(grid: &ModeGrid, b: &BaseState, m: f64, s: &[f64], shift: f64) -> Option<Pencil> {
    let tau = b.tau;
    let nn = s.len();
    // The weight μ = τ²ρ²ρ_r²/m³ of M₁ = μ e₃e₀ᵀ.
    let mu = |sv: f64| {
        let r2 = (2.0 * sv).exp();
        tau * tau * r2 * grid.rho_r * grid.rho_r / (m * m * m)
    };
    let mut mu_i = mu(s[0]);
    let mut j = BlockJacobian::zeros(NM, 0, nn);
    let mut da = Vec::with_capacity(nn - 1);
    let mut dc = Vec::with_capacity(nn - 1);
    // The base values at the nodes and midpoints, in increasing order (s_0, s_½, s_1, …).
    let pts: Vec<f64> = (0..2 * nn - 1)
        .map(|k| {
            if k % 2 == 0 {
                s[k / 2]
            } else {
                0.5 * (s[k / 2] + s[k / 2 + 1])
            }
        })
        .collect();
    let ys = b.y_many(&pts);
    let at = |k: usize| &ys[k * 5..(k + 1) * 5];
    let mut mi = [0.0; 64];
    mode_matrix_at(b.force, tau, m, s[0], at(0), &mut mi);
    let mut mnext = [0.0; 64];
    let mut mmid = [0.0; 64];
    let mut eye = [0.0; 64];
    for i in 0..NM {
        eye[i * NM + i] = 1.0;
    }
    // M₁ = μ e₃e₀ᵀ.
    let m1 = |v: f64| {
        let mut a = [0.0; 64];
        a[3 * NM] = v;
        a
    };
    for i in 0..nn - 1 {
        let h = s[i + 1] - s[i];
        let sm = 0.5 * (s[i] + s[i + 1]);
        mode_matrix_at(b.force, tau, m, s[i + 1], at(2 * i + 2), &mut mnext);
        mode_matrix_at(b.force, tau, m, sm, at(2 * i + 1), &mut mmid);
        let mut pa = [0.0; 64];
        let mut pc = [0.0; 64];
        for k in 0..64 {
            pa[k] = 0.5 * eye[k] + h / 8.0 * mi[k];
            pc[k] = 0.5 * eye[k] - h / 8.0 * mnext[k];
        }
        let qa = mul(&mmid, &pa);
        let qc = mul(&mmid, &pc);
        let (mu_n, mu_m) = (mu(s[i + 1]), mu(sm));
        let (m1i, m1n) = (m1(mu_i), m1(mu_n));
        // M₁_½ P = μ_½ e₃ (row 0 of P), M_½ M₁ = μ (column 3 of M_½) e₀ᵀ.
        let (mut ra, mut rc, mut ta, mut tc) = ([0.0; 64], [0.0; 64], [0.0; 64], [0.0; 64]);
        for k in 0..NM {
            ra[3 * NM + k] = mu_m * pa[k];
            rc[3 * NM + k] = mu_m * pc[k];
            ta[k * NM] = mmid[k * NM + 3] * mu_i;
            tc[k * NM] = mmid[k * NM + 3] * mu_n;
        }
        let mut dai = [0.0; 64];
        let mut dci = [0.0; 64];
        for k in 0..64 {
            dai[k] = -h / 6.0 * m1i[k] - 2.0 * h / 3.0 * (ra[k] + h / 8.0 * ta[k]);
            dci[k] = -h / 6.0 * m1n[k] - 2.0 * h / 3.0 * (rc[k] - h / 8.0 * tc[k]);
            j.a[i * 64 + k] = -eye[k] - h / 6.0 * mi[k] - 2.0 * h / 3.0 * qa[k] + shift * dai[k];
            j.c[i * 64 + k] = eye[k] - h / 6.0 * mnext[k] - 2.0 * h / 3.0 * qc[k] + shift * dci[k];
        }
        da.push(row3_col0(&dai));
        dc.push(row3_col0(&dci));
        mi = mnext;
        mu_i = mu_n;
    }
    // Boundary rows: pole conditions on w and f at s_a, far-field conditions at s_b.
    let mut e = [0.0; 4];
    let z = [0.0; 4];
    for k in 0..4 {
        e[k] = 1.0;
        let pw = pole_conditions(m, &e);
        for (r, &v) in pw.iter().enumerate() {
            j.ba[r * NM + k] = v;
            j.ba[(2 + r) * NM + 4 + k] = v;
        }
        e[k] = 0.0;
    }
    let rb = s[nn - 1].exp();
    let (t, _) = base::stresses(b.force, rb, &b.y(s[nn - 1]));
    for k in 0..4 {
        e[k] = 1.0;
        let cw = far_conditions(tau, m, rb, t, &e, &z);
        let cf = far_conditions(tau, m, rb, t, &z, &e);
        for r in 0..4 {
            j.bb[(4 + r) * NM + k] = cw[r];
            j.bb[(4 + r) * NM + 4 + k] = cf[r];
        }
        e[k] = 0.0;
    }
    if !j.a.iter().chain(j.c.iter()).all(|v| v.is_finite()) {
        return None;
    }
    let f = Factorization::new(&j).ok()?;
    Some(Pencil {
        f,
        da,
        dc,
        nodes: nn,
    })
}

impl Pencil {
    /// `−J₁ y` as a right-hand side (collocation rows, then 8 zero boundary rows).
    fn apply_j1(&self, y: &[f64], out: &mut [f64]) {
        out.iter_mut().for_each(|v| *v = 0.0);
        for i in 0..self.nodes - 1 {
            let ((ar, ac), (cr, cc)) = (&self.da[i], &self.dc[i]);
            let (yi, yn) = (&y[i * NM..(i + 1) * NM], &y[(i + 1) * NM..(i + 2) * NM]);
            for r in 0..NM {
                out[i * NM + r] = -(ac[r] * yi[0] + cc[r] * yn[0]);
            }
            let mut acc = 0.0;
            for k in 0..NM {
                acc += ar[k] * yi[k] + cr[k] * yn[k];
            }
            out[i * NM + 3] = -acc;
        }
    }
}

/// A starting point of the inverse iteration: a mode on its nodes and a shift (the predicted
/// eigenvalue, from a neighbouring (Δ, m) of the same branch).
pub struct Start<'a> {
    pub s: &'a [f64],
    pub y: &'a [f64],
    pub shift: f64,
}

/// The eigenvalue of the pencil nearest `start.shift` (0 without a start) at the base state
/// `b` for wavenumber m, on the grid of its τ, by inverse iteration with the factorized
/// `J₀ + σJ₁` (until λ = σ + 1/μ changes by less than 1e-11 |λ| + 1e-15 and the mode, with
/// max |w| = 1, by less than 1e-9 in a step: a test on λ itself, not on μ = 1/(λ − σ), whose
/// relative change grows as the shift nears the eigenvalue; 1e-15 in λ is ~1e-17 in Δ_n at
/// the slopes dλ/dΔ ≳ 6 of τ ≥ 26), started from the given mode (interpolated onto the new
/// nodes) or from a bump over the band. Following a branch from a neighbouring point this
/// way keeps to the lowest eigenvalue (the neutral one) past its zero, where another
/// eigenvalue may lie nearer zero. `None` when the matrix is singular or the iteration does
/// not settle (a complex pair nearest the shift) within 300 steps.
pub fn eigen(grid: &ModeGrid, b: &BaseState, m: f64, start: Option<Start>) -> Option<BandedEigen> {
    let s = grid.nodes(m);
    let shift = start.as_ref().map(|st| st.shift).unwrap_or(0.0);
    // A shift at an eigenvalue to working precision makes J₀ + σJ₁ singular: move it off by
    // a relative 1e-7 (inverse iteration then converges in a step or two).
    let (p, shift) = match assemble(grid, b, m, &s, shift) {
        Some(p) => (p, shift),
        None if shift != 0.0 => {
            let moved = shift * (1.0 + 1e-7);
            (assemble(grid, b, m, &s, moved)?, moved)
        }
        None => return None,
    };
    let nn = s.len();
    let dim = nn * NM;
    let mut y: Vec<f64> = match &start {
        Some(st) => {
            let k = st.s.len();
            let mut out = vec![0.0; dim];
            for (i, &si) in s.iter().enumerate() {
                if si < st.s[0] || si > st.s[k - 1] {
                    continue;
                }
                let r = st.s.partition_point(|&v| v <= si).clamp(1, k - 1);
                let t = (si - st.s[r - 1]) / (st.s[r] - st.s[r - 1]);
                for c in 0..NM {
                    out[i * NM + c] = st.y[(r - 1) * NM + c] * (1.0 - t) + st.y[r * NM + c] * t;
                }
            }
            out
        }
        None => {
            // A bump in w and f over the band.
            let (b0, b1) = grid.band;
            let sc = 0.5 * (b0 + b1);
            let wid = 0.5 * (b1 - b0) + 3.0 / m;
            (0..dim)
                .map(|k| {
                    let (i, c) = (k / NM, k % NM);
                    let g = (-((s[i] - sc) / wid).powi(2)).exp();
                    if c == 0 || c == 4 {
                        g
                    } else {
                        0.0
                    }
                })
                .collect()
        }
    };
    if !y.iter().any(|v| *v != 0.0) {
        y.iter_mut().step_by(NM).for_each(|v| *v = 1.0);
    }
    let mut rhs = vec![0.0; dim];
    let mut z = vec![0.0; dim];
    let mut work = Vec::new();
    let mut lambda_prev = f64::NAN;
    for it in 1..=300 {
        p.apply_j1(&y, &mut rhs);
        p.f.solve_into(&rhs, &mut z, &mut work);
        let yy: f64 = y.iter().map(|v| v * v).sum();
        let yz: f64 = y.iter().zip(&z).map(|(a, b)| a * b).sum();
        let mu = yz / yy;
        let imax = (0..nn)
            .max_by(|&a, &c| z[a * NM].abs().total_cmp(&z[c * NM].abs()))
            .unwrap_or(0);
        let scale = z[imax * NM];
        if !(scale.is_finite() && scale != 0.0 && mu.is_finite()) {
            return None;
        }
        // The change of direction (z/μ against y, both with w_max = 1).
        let mut diff = 0.0f64;
        for k in 0..dim {
            let v = z[k] / scale;
            diff = diff.max((v - y[k]).abs());
            y[k] = v;
        }
        let lambda = shift + 1.0 / mu;
        if (lambda - lambda_prev).abs() <= 1e-11 * lambda.abs() + 1e-15 && diff < 1e-9 {
            return Some(BandedEigen {
                lambda: shift + 1.0 / mu,
                s,
                y,
                iterations: it,
            });
        }
        lambda_prev = lambda;
    }
    None
}
