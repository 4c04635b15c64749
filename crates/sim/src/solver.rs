//! Newton's method with a backtracking line search on the total energy, a sparse Cholesky
//! factorization (faer, symbolic analysis with AMD done once and reused) and a diagonal
//! shift when the Hessian is not positive definite (Nocedal & Wright, *Numerical
//! Optimization*, 2nd ed., Alg. 3.3 "Cholesky with added multiple of the identity" and
//! Alg. 3.1 backtracking with the Armijo condition).
//!
//! Convergence: `max |g_i|` over free coordinate DOFs `≤ force_tol` and over free edge
//! angles `≤ force_tol · moment_arm` (a moment). Failure is a [`NewtonStatus`], never a panic.
//! At a converged state the unshifted Hessian is factorized once more if needed and
//! `stable` says whether it is positive definite.

pub use crate::energy_problem::EnergyProblem;
pub use crate::inexact_newton::Refactorization;
use crate::inexact_newton::{
    preconditioned_cg, CgOutcome, FactorizationCause as Cause, FactorizationCauses, RefactorPolicy,
};
pub use factorizer::{Factorizer, Ordering};
pub use phase_pinning::PhasePin;
use serde::{Deserialize, Serialize};

/// Why Newton stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum NewtonStatus {
    /// residual below tolerance
    Converged,
    /// iteration limit reached
    MaxIterations,
    /// no step satisfying the Armijo condition was found
    LineSearchFailed,
    /// the shifted Hessian could not be factorized
    FactorizationFailed,
    /// NaN or infinite values appeared
    NonFinite,
    /// the residual stopped decreasing (round-off floor) below `stagnation_tol`
    Stagnated,
}

impl NewtonStatus {
    /// Converged to the tolerance. A [`NewtonStatus::Stagnated`] solve is *not* a success:
    /// a residual that stopped falling may sit beside an unstable equilibrium (issue 10: at
    /// the onset of wrinkling Newton stagnated at 7e-7 on an unstable state), and the run
    /// protocol reduces the load step instead of accepting it.
    pub fn is_success(&self) -> bool {
        matches!(self, NewtonStatus::Converged)
    }
}

/// Statistics of one Newton solve.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct NewtonStats {
    /// outcome
    pub status: NewtonStatus,
    /// Newton iterations (steps taken)
    pub iterations: usize,
    /// final residual max |g| over free coordinates, relative to the force scale
    pub residual: f64,
    /// number of Hessian shifts applied
    pub shifts: usize,
    /// numeric factorizations
    pub factorizations: usize,
    /// unshifted Hessian positive definite at the final state
    pub stable: bool,
    /// preconditioned CG iterations (triangular solves with a held factor) for Newton
    /// directions that needed no new factorization
    #[serde(default)]
    pub cg_iterations: usize,
    /// why each numeric factorization was made
    #[serde(default)]
    pub causes: FactorizationCauses,
    /// a phase-pinned solve ([`Newton::solve_pinned`]): max |λ T₀| over the free DOFs at
    /// the final state relative to the force scale, the part of the unconstrained residual
    /// that the pin holds (the multiplier's force; 0 when not pinned)
    #[serde(default)]
    pub pin_force: f64,
    /// a phase-pinned solve whose unshifted Hessian is indefinite along the pinned rotation
    /// only: `stable` is then the certificate on the constraint's tangent space T₀⊥
    /// (module [`phase_pinning`]: one negative LDLᵀ pivot and ⟨T₀, H⁻¹T₀⟩ < 0)
    #[serde(default)]
    pub stable_only_pinned: bool,
    /// the energy of the final state minus that of the start \[J\] (≤ 0 for a descent, up to
    /// the line search's round-off slack; 0 in records written before it was kept)
    #[serde(default)]
    pub energy_change: f64,
    /// the residual of the start (as `residual`; 0 in records written before it was kept):
    /// with `residual`, what the solve did to it ([`crate::run`]: a solve cut by `max_iter`
    /// is continued only where that was worth it)
    #[serde(default)]
    pub start_residual: f64,
}

impl NewtonStats {
    /// A state the run may accept: converged, or stagnated at the round-off floor (residual
    /// below `stagnation_tol`, not halving in 3 iterations) *at a stable state* (unshifted
    /// Hessian positive definite: a minimum). A stagnation beside an unstable equilibrium
    /// (issue 10: 7e-7 at the onset of wrinkling) is never accepted.
    pub fn at_stable_equilibrium(&self) -> bool {
        self.stable
            && matches!(
                self.status,
                NewtonStatus::Converged | NewtonStatus::Stagnated
            )
    }
}

/// Options of the Newton solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonOptions {
    /// force scale \[N\] (the residual is reported relative to it)
    pub force_scale: f64,
    /// relative tolerance on the force residual
    pub rtol: f64,
    /// length converting edge-angle residuals (moments) to forces \[m\]
    pub moment_arm: f64,
    /// iteration limit
    pub max_iter: usize,
    /// a residual that has not halved in 3 iterations and is below this (relative) value
    /// ends the solve with [`NewtonStatus::Stagnated`]
    pub stagnation_tol: f64,
    /// where the Hessian is indefinite take the pure Newton step (LDLᵀ, full step) instead
    /// of a shifted descent step: converges to the nearby equilibrium whatever its
    /// stability (used to follow the axisymmetric branch beyond its loss of stability)
    pub follow_saddle: bool,
    /// preconditioned CG iterations allowed per Newton direction with the factor held
    /// from an earlier iterate before a new factorization is made (0: factorize every
    /// iteration); with [`Refactorization::SkiRental`] at least the price of a
    /// factorization in PCG iterations ([`RefactorPolicy::cost`])
    pub cg_iterations: usize,
    /// when the held factor is judged stale (and the next iterate's Hessian factorized)
    pub refactorization: Refactorization,
}

impl NewtonOptions {
    /// Options with `rtol`, 50 iterations and `stagnation_tol = 1e-5`.
    pub fn new(force_scale: f64, rtol: f64, moment_arm: f64) -> Self {
        NewtonOptions {
            force_scale,
            rtol,
            moment_arm,
            max_iter: 50,
            stagnation_tol: 1e-5,
            follow_saddle: false,
            cg_iterations: 0,
            refactorization: Refactorization::default(),
        }
    }
}

/// Workspace reused across Newton solves of one model.
pub struct Newton {
    /// the factorizer (symbolic analysis reused)
    pub fact: Factorizer,
    grad: Vec<f64>,
    hval: Vec<f64>,
    /// when the held factor goes stale (it outlives a solve: the next load step starts with
    /// the last one's certificate)
    refactor: RefactorPolicy,
}

impl Newton {
    /// Allocates the workspace and runs the symbolic analysis.
    pub fn new<M: EnergyProblem + ?Sized>(model: &M) -> Result<Self, String> {
        let fact = Factorizer::new(model)?;
        let refactor = RefactorPolicy::for_factor(&fact, model.pattern().nnz(), model.ndof());
        Ok(Newton {
            fact,
            grad: vec![0.0; model.ndof()],
            hval: vec![0.0; model.pattern().nnz()],
            refactor,
        })
    }

    /// Gradient of the last assembly (all DOFs; entries at fixed DOFs are reactions).
    pub fn gradient(&self) -> &[f64] {
        &self.grad
    }

    /// Hessian values (model pattern) of the last assembly: at the final state of a solve.
    pub fn hessian(&self) -> &[f64] {
        &self.hval
    }

    fn residual<M: EnergyProblem + ?Sized>(model: &M, opt: &NewtonOptions, grad: &[f64]) -> f64 {
        let mut r: f64 = 0.0;
        for (d, g) in grad.iter().enumerate() {
            if model.fixed()[d] {
                continue;
            }
            let v = if model.is_angle(d) {
                g.abs() / opt.moment_arm
            } else {
                g.abs()
            };
            r = r.max(v);
        }
        r / opt.force_scale
    }

    /// Minimizes the energy over the free DOFs of `x` (fixed DOFs keep their values).
    ///
    /// The Newton direction comes from preconditioned CG on the held factor
    /// ([`crate::inexact_newton`]) when `opt.cg_iterations > 0` and the factorizer holds a
    /// positive definite factor (of an earlier iterate or solve); a new factorization is made
    /// only where CG does not meet its forcing term in that many iterations, meets negative
    /// curvature, or gives a direction the line search rejects, and at the iterate after a
    /// CG solve the [`Refactorization`] rule judges stale. Whatever the route, the solve
    /// ends with the factorization of the unshifted Hessian of the final state: `stable` is
    /// its success (a Cholesky factorization without shift exists iff the Hessian is positive
    /// definite), and the factor held afterwards is that of the final state's Hessian.
    pub fn solve<M: EnergyProblem + ?Sized>(
        &mut self,
        model: &M,
        x: &mut [f64],
        opt: &NewtonOptions,
    ) -> NewtonStats {
        self.solve_pinned(model, x, opt, None)
    }

    /// [`Newton::solve`] with the pattern's azimuthal phase held by `pin` (module
    /// [`phase_pinning`]): every direction is the bordered (constrained) Newton step, the
    /// residual is that of `g − λ T₀`, and the stability certificate is that of the Hessian
    /// on T₀⊥. `pin_force` reports the multiplier's force at the final state.
    pub fn solve_pinned<M: EnergyProblem + ?Sized>(
        &mut self,
        model: &M,
        x: &mut [f64],
        opt: &NewtonOptions,
        pin: Option<&PhasePin>,
    ) -> NewtonStats {
        let mut st = NewtonStats {
            status: NewtonStatus::MaxIterations,
            iterations: 0,
            residual: f64::INFINITY,
            shifts: 0,
            factorizations: 0,
            stable: false,
            cg_iterations: 0,
            causes: FactorizationCauses::default(),
            pin_force: 0.0,
            stable_only_pinned: false,
            energy_change: 0.0,
            start_residual: 0.0,
        };
        let mut e_start = None;
        let n = x.len();
        let mut dir = vec![0.0; n];
        // with a pin: the projected gradient g − λ T₀ and P⁻¹T₀ for the factor held
        let mut pgrad = vec![0.0; if pin.is_some() { n } else { 0 }];
        let mut w = vec![0.0; pgrad.len()];
        let mut trial = vec![0.0; n];
        let mut best = f64::INFINITY;
        let mut since_best = 0usize;
        let mut last_shift = 0.0f64;
        let mut stale = false;
        let mut indefinite_seen = false;
        let trace = std::env::var_os("SHELLINDENT_NEWTON_TRACE").is_some();
        // PCG iterations per Newton direction: with the ski-rental rule at least the price
        // of a factorization (a direction is never worth more)
        let limit = match opt.refactorization {
            Refactorization::HalfLimit => opt.cg_iterations,
            Refactorization::SkiRental => {
                opt.cg_iterations.max(self.refactor.cost().ceil() as usize)
            }
        };
        'newton: loop {
            let (e0, mean_diag) = model.assemble(x, &mut self.grad, &mut self.hval);
            st.residual = match pin {
                Some(p) => {
                    let lambda = p.projected_gradient(&self.grad, &mut pgrad);
                    st.pin_force = p
                        .generator()
                        .iter()
                        .fold(0.0f64, |a, t| a.max((lambda * t).abs()))
                        / opt.force_scale;
                    Self::residual(model, opt, &pgrad)
                }
                None => Self::residual(model, opt, &self.grad),
            };
            if !e0.is_finite() || !st.residual.is_finite() {
                st.status = NewtonStatus::NonFinite;
                return st;
            }
            if e_start.is_none() {
                st.start_residual = st.residual;
            }
            st.energy_change = e0 - *e_start.get_or_insert(e0);
            let end = if st.residual <= opt.rtol {
                Some(NewtonStatus::Converged)
            } else {
                if st.residual < 0.5 * best {
                    best = st.residual;
                    since_best = 0;
                } else {
                    since_best += 1;
                }
                if since_best >= 3 && st.residual <= opt.stagnation_tol {
                    Some(NewtonStatus::Stagnated)
                } else if st.iterations >= opt.max_iter {
                    Some(NewtonStatus::MaxIterations)
                } else {
                    None
                }
            };
            if let Some(status) = end {
                // the stability certificate: Cholesky of the unshifted Hessian
                st.factorizations += 1;
                st.causes.add(Cause::Certificate);
                st.stable = self.fact.factorize(model, &self.hval);
                if let (false, Some(p)) = (st.stable, pin) {
                    st.factorizations += 1;
                    st.causes.add(Cause::Certificate);
                    st.stable_only_pinned = self.stable_on_pinned_subspace(model, p, &mut w);
                    st.stable = st.stable_only_pinned;
                }
                st.status = status;
                return st;
            }
            // a CG solve that says the held factor has gone stale (`opt.refactorization`):
            // this iterate's Hessian is factorized (the new factor serves the next ones)
            let mut try_cg = opt.cg_iterations > 0 && self.fact.holds_spd_factor() && !stale;
            // the cause of a factorization at this iterate, if one is made
            let mut cause = if stale && self.fact.holds_spd_factor() {
                Cause::Stale
            } else {
                Cause::NoFactor
            };
            stale = false;
            loop {
                let mut from_cg = false;
                let mut pd = true;
                if try_cg {
                    try_cg = false;
                    let eta = st.residual.sqrt().clamp(1e-6, 1e-2);
                    let t0 = std::time::Instant::now();
                    let (out, its) = preconditioned_cg(
                        model,
                        &mut self.fact,
                        &self.hval,
                        &self.grad,
                        eta,
                        limit,
                        pin.map(|p| p.generator()),
                        &mut dir,
                    );
                    st.cg_iterations += its;
                    if trace {
                        let t = t0.elapsed().as_secs_f64();
                        eprintln!("            cg: {out:?} after {its} iterations, {t:.3} s (a factorization: {:.1} iterations)", self.refactor.cost());
                    }
                    from_cg = out == CgOutcome::Converged;
                    cause = match out {
                        CgOutcome::IterationLimit => Cause::CgLimit,
                        _ => Cause::NegativeCurvature,
                    };
                    stale = match opt.refactorization {
                        Refactorization::HalfLimit => {
                            from_cg && 2 * its >= opt.cg_iterations.max(4)
                        }
                        Refactorization::SkiRental => {
                            let generation = self.fact.generation();
                            self.refactor.record(generation, its);
                            from_cg && self.refactor.stale(generation)
                        }
                    };
                }
                if !from_cg {
                    // following a branch whose Hessian was indefinite at an earlier iterate
                    // of this solve: straight to LDLᵀ (which also gives the Newton step of a
                    // positive definite Hessian; the final certificate decides stability)
                    pd = !(opt.follow_saddle && indefinite_seen)
                        && {
                            st.factorizations += 1;
                            st.causes.add(cause);
                            let t0 = std::time::Instant::now();
                            let ok = self.fact.factorize(model, &self.hval);
                            if trace {
                                let t = t0.elapsed().as_secs_f64();
                                let (ff, fs) = self.fact.flops();
                                eprintln!("            factorization ({cause:?}): spd {ok}, {t:.3} s ({ff:.3e} flops; a solve {fs:.3e}, H {} entries)", self.hval.len());
                            }
                            ok
                        };
                    if !pd && opt.follow_saddle {
                        indefinite_seen = true;
                        st.factorizations += 1;
                        st.causes.add(Cause::Indefinite);
                        if !self.fact.factorize_indefinite(model, &self.hval) {
                            st.status = NewtonStatus::FactorizationFailed;
                            return st;
                        }
                        if !self.bordered_direction(model, x, pin, &mut w, &mut dir) {
                            st.status = NewtonStatus::FactorizationFailed;
                            return st;
                        }
                        if !take_full_step(model, x, &dir, &mut trial, &mut st) {
                            return st;
                        }
                        continue 'newton;
                    }
                    if !pd {
                        // start a decade below the shift that worked last (the Hessian changes
                        // little between iterations), never below 1e-8 of the mean diagonal
                        let mut mu = (0.1 * last_shift).max(1e-8 * mean_diag);
                        let mut ok = false;
                        let diag: Vec<f64> =
                            (0..n).map(|d| self.hval[model.pattern().diag(d)]).collect();
                        for _ in 0..30 {
                            for d in 0..n {
                                if !model.fixed()[d] {
                                    self.hval[model.pattern().diag(d)] = diag[d] + mu;
                                }
                            }
                            st.shifts += 1;
                            st.factorizations += 1;
                            st.causes.add(Cause::Shift);
                            if self.fact.factorize(model, &self.hval) {
                                ok = true;
                                last_shift = mu;
                                break;
                            }
                            mu *= 10.0;
                        }
                        for d in 0..n {
                            self.hval[model.pattern().diag(d)] = diag[d];
                        }
                        if !ok {
                            st.status = NewtonStatus::FactorizationFailed;
                            return st;
                        }
                    }
                    if !self.bordered_direction(model, x, pin, &mut w, &mut dir) {
                        st.status = NewtonStatus::FactorizationFailed;
                        return st;
                    }
                }
                if trace {
                    self.trace_direction(model, &dir, pd, if pd { 0.0 } else { last_shift }, &st);
                }
                let slope: f64 = (0..n)
                    .filter(|&d| !model.fixed()[d])
                    .map(|d| self.grad[d] * dir[d])
                    .sum();
                if from_cg && (slope.is_nan() || slope >= 0.0) {
                    // not a descent direction: factorize after all
                    cause = Cause::Rejected;
                    continue;
                }
                if from_cg && opt.follow_saddle {
                    // following a branch: the full Newton step, as with the LDLᵀ factor (a
                    // line search on the energy would leave an unstable branch whose
                    // Hessian CG did not see to be indefinite)
                    if !take_full_step(model, x, &dir, &mut trial, &mut st) {
                        return st;
                    }
                    break;
                }
                let (e0, mag) = model.energy(x);
                // the round-off of the energy sum: the membrane energy of a face carries the
                // cancellation of its strain (a − A, relative 1e-16/|ε|), ~1e-12 of the
                // magnitude. (1e-10 accepted energy *increases* of 3e-7..2e-6 J along the
                // near-zero rotation mode of the wrinkled states, 66.5k nodes: each undid the
                // last iteration's gain, the residual alternating 2e-8 / 2.5e-6)
                let slack = 1e-12 * mag;
                let mut alpha = 1.0;
                let mut accepted = false;
                for _ in 0..40 {
                    for d in 0..n {
                        trial[d] = x[d] + alpha * dir[d];
                    }
                    let (e1, _) = model.energy(&trial);
                    if e1.is_finite() && e1 <= e0 + 1e-4 * alpha * slope.min(0.0) + slack {
                        if trace {
                            eprintln!(
                                "            alpha {alpha:.3e}, e1 - e0 {:.3e}, slope {slope:.3e}, slack {slack:.3e}{}",
                                e1 - e0,
                                if from_cg { ", from CG" } else { "" }
                            );
                        }
                        accepted = true;
                        break;
                    }
                    alpha *= 0.5;
                }
                if !accepted && from_cg {
                    cause = Cause::Rejected;
                    continue;
                }
                st.iterations += 1;
                if !accepted && st.residual <= opt.stagnation_tol {
                    // no decrease of the energy above its round-off along a descent
                    // direction: the floor is reached; the certificate decides as for
                    // a stagnated residual
                    st.factorizations += 1;
                    st.causes.add(Cause::Certificate);
                    st.stable = self.fact.factorize(model, &self.hval);
                    if let (false, Some(p)) = (st.stable, pin) {
                        st.factorizations += 1;
                        st.causes.add(Cause::Certificate);
                        st.stable_only_pinned = self.stable_on_pinned_subspace(model, p, &mut w);
                        st.stable = st.stable_only_pinned;
                    }
                    st.status = NewtonStatus::Stagnated;
                    return st;
                }
                if !accepted {
                    st.status = NewtonStatus::LineSearchFailed;
                    return st;
                }
                x.copy_from_slice(&trial);
                break;
            }
        }
    }

    /// The Newton direction with the factor held: `−P⁻¹g` over the free DOFs, and with a
    /// pin the bordered step ([`PhasePin::project`], one more solve for `w = P⁻¹T₀`). False
    /// where the pin's Schur complement ⟨T₀, w⟩ is zero or not finite.
    fn bordered_direction<M: EnergyProblem + ?Sized>(
        &mut self,
        model: &M,
        x: &[f64],
        pin: Option<&PhasePin>,
        w: &mut [f64],
        dir: &mut [f64],
    ) -> bool {
        for d in 0..dir.len() {
            dir[d] = if model.fixed()[d] { 0.0 } else { -self.grad[d] };
        }
        self.fact.solve(dir);
        free_only(model, dir);
        let Some(p) = pin else {
            return true;
        };
        w.copy_from_slice(p.generator());
        self.fact.solve(w);
        free_only(model, w);
        p.project(w, p.violation(x), dir).is_some()
    }

    /// The certificate of a pinned state whose Hessian (held in `hval`) is not positive
    /// definite: positive definite on T₀⊥ iff exactly one LDLᵀ pivot is negative and
    /// ⟨T₀, H⁻¹T₀⟩ < 0 (module [`phase_pinning`], the inertia of the bordered matrix).
    fn stable_on_pinned_subspace<M: EnergyProblem + ?Sized>(
        &mut self,
        model: &M,
        pin: &PhasePin,
        w: &mut [f64],
    ) -> bool {
        if !self.fact.factorize_indefinite(model, &self.hval) {
            return false;
        }
        if self.fact.negative_pivots() != Some(1) {
            return false;
        }
        w.copy_from_slice(pin.generator());
        self.fact.solve(w);
        free_only(model, w);
        let tw: f64 = pin
            .generator()
            .iter()
            .zip(w.iter())
            .map(|(a, b)| a * b)
            .sum();
        tw < 0.0
    }
}

/// Zeroes the fixed DOFs of `v`.
fn free_only<M: EnergyProblem + ?Sized>(model: &M, v: &mut [f64]) {
    for (d, x) in v.iter_mut().enumerate() {
        if model.fixed()[d] {
            *x = 0.0;
        }
    }
}

/// The full Newton step `x ← x + dir` over the free DOFs (following a branch, without a
/// line search), counted in `st`; false (and `st.status` = `NonFinite`, `x` unchanged)
/// where the new state is not finite.
fn take_full_step<M: EnergyProblem + ?Sized>(
    model: &M,
    x: &mut [f64],
    dir: &[f64],
    trial: &mut [f64],
    st: &mut NewtonStats,
) -> bool {
    for d in 0..x.len() {
        trial[d] = if model.fixed()[d] {
            x[d]
        } else {
            x[d] + dir[d]
        };
    }
    st.iterations += 1;
    if !trial.iter().all(|v| v.is_finite()) {
        st.status = NewtonStatus::NonFinite;
        return false;
    }
    x.copy_from_slice(trial);
    true
}

mod factorizer;
pub mod phase_pinning;
mod supernodal;
#[cfg(test)]
mod tests;
mod trace;
