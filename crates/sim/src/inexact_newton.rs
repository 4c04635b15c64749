//! The Newton direction without a new factorization: preconditioned conjugate gradients on
//! `H_k d = −g_k`, the preconditioner being the Cholesky factor the solver already holds
//! (of an earlier iterate's or load step's Hessian, possibly shifted). Where the Hessian
//! changes little between iterates `P⁻¹H_k` is close to the identity and a few triangular
//! solves replace a numeric factorization (on the 66.5k-node wrinkle mesh a factorization
//! costs about 50 triangular solves).
//!
//! Inexact Newton (Dembo, Eisenstat & Steihaug, SIAM J. Numer. Anal. 19, 1982): with the
//! forcing term `‖H_k d + g_k‖ ≤ η_k ‖g_k‖`, `η_k → 0` like `‖g_k‖`, the convergence stays
//! quadratic, and with `η_k ~ ‖g_k‖^{1/2}` of order 3/2. Here `η_k` is the square root of
//! the relative force residual of the iterate (clamped to `[1e-6, 1e-2]`: each Newton
//! iteration gains at least two decades while far from the solution), measured in the
//! preconditioner's norm `rᵀP⁻¹r`. PCG is the
//! classical algorithm (Saad, *Iterative Methods for Sparse Linear Systems*, 2nd ed.,
//! Alg. 9.1); a direction of non-positive curvature `pᵀH_k p ≤ 0` ends it (the Hessian is
//! not positive definite there: the caller factorizes, shifts or follows the saddle, as it
//! did before), as does reaching the iteration limit (the preconditioner is stale: the
//! caller refactorizes).
//!
//! With the phase pinned (`constraint = Some(T₀)`, [`crate::solver::phase_pinning`]) the
//! solve is projected PCG with the constraint preconditioner [P T₀; T₀ᵀ 0] (Gould, Hribar &
//! Nocedal, SIAM J. Sci. Comput. 23, 2001): each preconditioned residual P⁻¹r is projected
//! onto T₀⊥ in the P-metric (`z − w ⟨T₀, z⟩/⟨T₀, w⟩`, `w = P⁻¹T₀`, one more triangular
//! solve per call), so every iterate satisfies ⟨T₀, d⟩ = 0 and CG minimizes the quadratic
//! model on T₀⊥; its curvature test then sees the Hessian on T₀⊥ only (the pinned rotation's
//! near-zero eigenvalue is out of the Krylov space).

use crate::solver::EnergyProblem;
use crate::solver::Factorizer;
use serde::{Deserialize, Serialize};

/// Why the numeric factorizations of one Newton solve were made, one counter per cause
/// (their sum is [`crate::solver::NewtonStats::factorizations`]; 32-bit counters keep the
/// statistics, which the run's errors carry, small).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct FactorizationCauses {
    /// the unshifted Hessian of the final state (the stability certificate)
    pub certificate: u32,
    /// no positive definite factor held to precondition CG (first solve, after a failed
    /// or an indefinite factorization), or CG disabled (`cg_iterations = 0`)
    pub no_factor: u32,
    /// the held factor judged stale by the refactorization policy
    pub stale: u32,
    /// CG reached its iteration limit
    pub cg_limit: u32,
    /// CG met a direction of non-positive curvature
    pub negative_curvature: u32,
    /// the CG direction was no descent direction, or the line search rejected it
    pub rejected: u32,
    /// shifted Hessians (one per shift tried)
    pub shift: u32,
    /// LDLᵀ of an indefinite Hessian (following a branch beyond its loss of stability)
    pub indefinite: u32,
}

impl FactorizationCauses {
    /// Adds the counts of `other` (the solves of one load step taken together).
    pub fn absorb(&mut self, other: &FactorizationCauses) {
        self.certificate += other.certificate;
        self.no_factor += other.no_factor;
        self.stale += other.stale;
        self.cg_limit += other.cg_limit;
        self.negative_curvature += other.negative_curvature;
        self.rejected += other.rejected;
        self.shift += other.shift;
        self.indefinite += other.indefinite;
    }
}

/// One cause of a numeric factorization (a counter of [`FactorizationCauses`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FactorizationCause {
    /// see [`FactorizationCauses::certificate`]
    Certificate,
    /// see [`FactorizationCauses::no_factor`]
    NoFactor,
    /// see [`FactorizationCauses::stale`]
    Stale,
    /// see [`FactorizationCauses::cg_limit`]
    CgLimit,
    /// see [`FactorizationCauses::negative_curvature`]
    NegativeCurvature,
    /// see [`FactorizationCauses::rejected`]
    Rejected,
    /// see [`FactorizationCauses::shift`]
    Shift,
    /// see [`FactorizationCauses::indefinite`]
    Indefinite,
}

impl FactorizationCauses {
    /// Counts one factorization made for `cause`.
    pub fn add(&mut self, cause: FactorizationCause) {
        use FactorizationCause as C;
        *match cause {
            C::Certificate => &mut self.certificate,
            C::NoFactor => &mut self.no_factor,
            C::Stale => &mut self.stale,
            C::CgLimit => &mut self.cg_limit,
            C::NegativeCurvature => &mut self.negative_curvature,
            C::Rejected => &mut self.rejected,
            C::Shift => &mut self.shift,
            C::Indefinite => &mut self.indefinite,
        } += 1;
    }

    /// All factorizations counted.
    pub fn total(&self) -> usize {
        (self.certificate
            + self.no_factor
            + self.stale
            + self.cg_limit
            + self.negative_curvature
            + self.rejected
            + self.shift
            + self.indefinite) as usize
    }
}

impl std::fmt::Display for FactorizationCauses {
    /// The non-zero counters, e.g. `certificate 1, cg limit 2`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let parts = [
            ("certificate", self.certificate),
            ("no factor", self.no_factor),
            ("stale", self.stale),
            ("cg limit", self.cg_limit),
            ("negative curvature", self.negative_curvature),
            ("rejected", self.rejected),
            ("shift", self.shift),
            ("indefinite", self.indefinite),
        ];
        let mut first = true;
        for (name, k) in parts.iter().filter(|(_, k)| *k > 0) {
            write!(f, "{}{name} {k}", if first { "" } else { ", " })?;
            first = false;
        }
        Ok(())
    }
}

/// How much faster the numeric factorization runs per floating-point operation than a PCG
/// iteration (triangular solves and the product with `H` are memory-bound, the supernodal
/// factorization runs dense matrix products). Measured on this project's 2-core machine
/// (`SHELLINDENT_NEWTON_TRACE` wall times, load 8–14, τ = 52.5 wrinkle meshes): 9.4k
/// nodes, 2.0e10 flops per factorization and 6.8e7 per PCG iteration (ratio 296), mean
/// 1.31 s per factorization (45) against 0.085 s per PCG iteration (990): 15.4, so 19;
/// 66.5k nodes, 4.1e11 and 6.4e8 (ratio 642), 38.9 s (10) against 1.21 s (155): 32.1, so 20.
pub const FACTORIZATION_FLOP_ADVANTAGE: f64 = 20.0;

/// When to refactorize: the held factor (of an earlier iterate, or the previous load
/// step's stability certificate) is kept while PCG needs about as many iterations as it
/// did right after the factorization; the iterations beyond that count, summed over the
/// Newton directions solved with the factor, are what its staleness has cost. Once they
/// reach the price of a factorization (in PCG iterations, [`RefactorPolicy::cost`]) the
/// next iterate's Hessian is factorized: the rule of ski rental, which never pays more
/// than twice the cheaper of "refactorize at once" and "never refactorize".
#[derive(Clone, Debug)]
pub struct RefactorPolicy {
    cost: f64,
    generation: u64,
    fresh: Option<usize>,
    excess: f64,
}

impl RefactorPolicy {
    /// A policy for factorizations worth `cost` PCG iterations.
    pub fn new(cost: f64) -> Self {
        RefactorPolicy {
            cost: cost.max(1.0),
            generation: u64::MAX,
            fresh: None,
            excess: 0.0,
        }
    }

    /// The price of a numeric factorization in PCG iterations estimated from the symbolic
    /// factor ([`Factorizer::flops`]) and the Hessian's stored entries (upper triangle), with
    /// [`FACTORIZATION_FLOP_ADVANTAGE`].
    pub fn for_factor(fact: &Factorizer, hessian_entries: usize, dofs: usize) -> Self {
        let (factorization, solve) = fact.flops();
        let cg = solve + 4.0 * hessian_entries as f64 + 12.0 * dofs as f64;
        Self::new(factorization / cg / FACTORIZATION_FLOP_ADVANTAGE)
    }

    /// The price of a factorization in PCG iterations.
    pub fn cost(&self) -> f64 {
        self.cost
    }

    /// Records a PCG solve of `its` iterations with the factor of `generation`.
    pub fn record(&mut self, generation: u64, its: usize) {
        if generation != self.generation {
            self.generation = generation;
            self.fresh = None;
            self.excess = 0.0;
        }
        match self.fresh {
            None => self.fresh = Some(its),
            Some(f) => self.excess += its.saturating_sub(f) as f64,
        }
    }

    /// Whether the factor of `generation` has cost a factorization's worth of extra PCG
    /// iterations.
    pub fn stale(&self, generation: u64) -> bool {
        generation == self.generation && self.excess >= self.cost
    }
}

/// When the factor held to precondition CG is replaced by a factorization of the current
/// Hessian (see [`crate::inexact_newton`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Refactorization {
    /// after a PCG solve that met its forcing term in at least half of `cg_iterations`
    /// iterations; the default. (Session 5's rule also refactorized at the iterate after a
    /// solve that reached the limit, though the factor had just been renewed there: on the
    /// 66.5k-node wrinkle mesh 1 of 8 factorizations of a load step)
    #[default]
    HalfLimit,
    /// the extra PCG iterations spent with the factor reach the price of a factorization
    /// ([`RefactorPolicy`]). Measured against `HalfLimit` (session 5's) from the same
    /// wrinkled state (66.5k nodes, Δ = 11.5, one load step): 4 factorizations and 227 PCG
    /// iterations against 8 and 99, the same CPU time (138.5 s, 139.1 s); on 9.4k nodes
    /// more Newton iterations (20 against 12): not the default
    SkiRental,
}

/// How a preconditioned CG solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CgOutcome {
    /// the forcing term was met
    Converged,
    /// a direction of non-positive curvature was met
    NegativeCurvature,
    /// the iteration limit was reached
    IterationLimit,
}

/// Solves `H d = −g` over the free DOFs by PCG with the factor held by `fact` as the
/// preconditioner, to `sqrt(rᵀz / r₀ᵀz₀) ≤ eta` (z the preconditioned residual). `d` is
/// zero at fixed DOFs. With `constraint = Some(T₀)` the minimizer of the quadratic model on
/// ⟨T₀, d⟩ = 0 (module doc). Returns the outcome and the iterations (each one triangular
/// solve pair and one product with `H`).
#[allow(clippy::too_many_arguments)] // the solver's state, passed apart
pub fn preconditioned_cg<M: EnergyProblem + ?Sized>(
    model: &M,
    fact: &mut Factorizer,
    hval: &[f64],
    grad: &[f64],
    eta: f64,
    max_iter: usize,
    constraint: Option<&[f64]>,
    d: &mut [f64],
) -> (CgOutcome, usize) {
    let n = grad.len();
    let free = |v: &mut [f64]| {
        for (k, x) in v.iter_mut().enumerate() {
            if model.fixed()[k] {
                *x = 0.0;
            }
        }
    };
    // P⁻¹T₀ and ⟨T₀, P⁻¹T₀⟩ for the projection
    let projector = match constraint {
        Some(t) => {
            let mut w = t.to_vec();
            fact.solve(&mut w);
            free(&mut w);
            let tw = dot(t, &w);
            if tw.is_nan() || tw <= 0.0 {
                // P is not positive definite: as a non-positive rᵀz below
                return (CgOutcome::NegativeCurvature, 0);
            }
            Some((t, w, tw))
        }
        None => None,
    };
    let project = |z: &mut [f64]| {
        if let Some((t, w, tw)) = &projector {
            let a = dot(t, z) / tw;
            for (zk, wk) in z.iter_mut().zip(w) {
                *zk -= a * wk;
            }
        }
    };
    d.iter_mut().for_each(|v| *v = 0.0);
    let mut r: Vec<f64> = (0..n)
        .map(|k| if model.fixed()[k] { 0.0 } else { -grad[k] })
        .collect();
    let mut z = r.clone();
    fact.solve(&mut z);
    free(&mut z);
    project(&mut z);
    let mut rz = dot(&r, &z);
    let rz0 = rz;
    if rz0.is_nan() || rz0 <= 0.0 {
        // zero gradient (nothing to solve) or a preconditioner that is not positive definite
        return (
            if rz0 == 0.0 {
                CgOutcome::Converged
            } else {
                CgOutcome::NegativeCurvature
            },
            0,
        );
    }
    let mut p = z.clone();
    let mut hp = vec![0.0; n];
    for it in 1..=max_iter {
        model.pattern().sym_matvec(hval, &p, &mut hp);
        free(&mut hp);
        let php = dot(&p, &hp);
        if php.is_nan() || php <= 0.0 {
            return (CgOutcome::NegativeCurvature, it);
        }
        let alpha = rz / php;
        for k in 0..n {
            d[k] += alpha * p[k];
            r[k] -= alpha * hp[k];
        }
        z.copy_from_slice(&r);
        fact.solve(&mut z);
        free(&mut z);
        project(&mut z);
        let rz_new = dot(&r, &z);
        if rz_new.sqrt() <= eta * rz0.sqrt() {
            return (CgOutcome::Converged, it);
        }
        let beta = rz_new / rz;
        rz = rz_new;
        for k in 0..n {
            p[k] = z[k] + beta * p[k];
        }
    }
    (CgOutcome::IterationLimit, max_iter)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ShellModel;

    /// A clamped cap, deformed: PCG preconditioned by the factor of the Hessian
    /// of another state solves the Hessian system of this one to the forcing term, checked
    /// against the direct solve with this state's own factor; with its own factor as the
    /// preconditioner it converges in one iteration (P⁻¹H = I).
    /// The ski-rental rule: the first PCG count after a factorization is the reference, the
    /// iterations beyond it add up until they reach the price of a factorization; another
    /// factor (generation) starts afresh.
    #[test]
    fn refactor_policy_is_ski_rental_on_the_extra_iterations() {
        let mut p = RefactorPolicy::new(10.0);
        p.record(1, 6);
        assert!(!p.stale(1));
        p.record(1, 9); // 3 beyond the reference 6
        p.record(1, 5); // none
        p.record(1, 12); // 6 more: 9 in all
        assert!(!p.stale(1));
        p.record(1, 7); // 10
        assert!(p.stale(1));
        assert!(!p.stale(2), "another factor is not stale");
        p.record(2, 30);
        assert!(!p.stale(2), "its first solve is the reference");
        assert_eq!(RefactorPolicy::new(0.1).cost(), 1.0);
    }

    #[test]
    fn pcg_with_a_stale_factor_matches_the_direct_solve() {
        let m = ShellModel::clamped_test_cap(0.5, 0.1, 0.0);
        let bump = |s: f64| {
            let mut x = m.x_ref.clone();
            for (k, v) in x.iter_mut().enumerate().take(3 * m.n_nodes()) {
                if !m.fixed[k] {
                    *v += s * ((k as f64) * 0.37).sin();
                }
            }
            x
        };
        let (xa, xb) = (bump(0.0), bump(3e-4));
        let n = m.ndof();
        let (mut ga, mut ha) = (vec![0.0; n], vec![0.0; m.pattern.nnz()]);
        let (mut gb, mut hb) = (vec![0.0; n], vec![0.0; m.pattern.nnz()]);
        m.assemble(&xa, &mut ga, &mut ha);
        m.assemble(&xb, &mut gb, &mut hb);
        let mut fact = Factorizer::new(&m).expect("symbolic");
        assert!(fact.factorize(&m, &hb), "the test state must be stable");
        let mut direct: Vec<f64> = (0..n)
            .map(|k| if m.fixed[k] { 0.0 } else { -gb[k] })
            .collect();
        fact.solve(&mut direct);
        let mut d = vec![0.0; n];
        let (out, its) = preconditioned_cg(&m, &mut fact, &hb, &gb, 1e-10, 5, None, &mut d);
        assert_eq!((out, its), (CgOutcome::Converged, 1));
        assert!(fact.factorize(&m, &ha));
        let (out, its) = preconditioned_cg(&m, &mut fact, &hb, &gb, 1e-10, 200, None, &mut d);
        assert_eq!(out, CgOutcome::Converged);
        assert!(its > 1, "a stale factor is not exact: {its}");
        let scale = direct.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let err = d
            .iter()
            .zip(&direct)
            .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
        // η = 1e-10 in the P-norm: the error is of that order relative to the solution
        assert!(err <= 1e-7 * scale, "{err} vs {scale}");
        // an indefinite Hessian is reported, not solved
        let mut hneg = hb.clone();
        for k in 0..n {
            if !m.fixed[k] {
                hneg[m.pattern.diag(k)] -= 10.0 * hb[m.pattern.diag(k)].abs();
            }
        }
        let (out, _) = preconditioned_cg(&m, &mut fact, &hneg, &gb, 1e-10, 50, None, &mut d);
        assert_eq!(out, CgOutcome::NegativeCurvature);
    }
}
