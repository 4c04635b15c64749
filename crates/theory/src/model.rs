//! The one shape every theory model has (design notes, "Models share one shape").
//!
//! A [`Model`] holds its parameters and its solver tolerance, and solves at a prescribed
//! depth Δ (or force F, where it supports that: [`Control`]) from an optional guess, the
//! solution at a neighbouring depth for continuation. Its solution answers the same
//! questions the same way ([`ModelSolution`]): depth, force, profiles on its mesh, the hoop
//! stress (its minimum, and the zone where it is not tensile: the compressive annulus of an
//! axisymmetric shell, the wrinkled annulus `L_I < ρ < L_O` of the tension field), and the
//! solver statistics. Every failure is a [`TheoryError`]; every sweep over depths goes
//! through [`crate::continuation`], with its one failure policy.
//!
//! The models: [`crate::membrane::MembraneShell`] (axisymmetric, τ = ∞),
//! [`crate::bending::BendingShell`] (axisymmetric, finite τ),
//! [`crate::tension_field::TensionField`] (wrinkled, τ = ∞). A linear-stability model
//! (issue 12) or the linear regime (`F = k(τ)Δ`, [`crate::bending::linear_stiffness`])
//! plugs in the same way: a solution is a state at a depth with its force and profiles.
//!
//! All quantities are dimensionless as in the SI (eq. (1) [ndim:p>0]): Δ = δR/ℓ_p²,
//! F = f/(pℓ_p²), ρ = r/ℓ_p, stresses in units of pR.

use crate::TheoryError;
use shellindent_bvp::Stats;

/// What is prescribed at the indenter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Control {
    /// The depth Δ; the force F is found.
    Depth(f64),
    /// The force F; the depth Δ is found.
    Force(f64),
}

impl Control {
    /// The prescribed value.
    pub fn value(self) -> f64 {
        match self {
            Control::Depth(v) | Control::Force(v) => v,
        }
    }
    /// The same kind of control with another value.
    pub fn with_value(self, v: f64) -> Control {
        match self {
            Control::Depth(_) => Control::Depth(v),
            Control::Force(_) => Control::Force(v),
        }
    }
    /// `Δ = 4` or `F = 4`, for messages.
    pub fn describe(self) -> String {
        match self {
            Control::Depth(d) => format!("Δ = {d}"),
            Control::Force(f) => format!("F = {f}"),
        }
    }
    /// Check that the prescribed value is a finite number > 0.
    pub fn check(self) -> Result<(), TheoryError> {
        match self {
            Control::Depth(d) => check_positive("the indentation depth Δ", d),
            Control::Force(f) => check_positive("the indentation force F", f),
        }
    }
}

/// Check that `v` is a finite number > 0.
pub(crate) fn check_positive(name: &'static str, v: f64) -> Result<(), TheoryError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(TheoryError::OutOfRange {
            name,
            value: v,
            range: "(0, ∞)",
        })
    }
}

/// The deepest indentation the tension-field model accepts, Δ ≤ 10⁴ (its asymptotes are
/// tested there, `tests/tension_field.rs`). Beyond, a depth is rejected at once instead of
/// failing after a long continuation.
pub const MAX_DEPTH: f64 = 1e4;

/// The deepest indentation the axisymmetric membrane model accepts, Δ ≤ 10⁴ (issue 11). Past
/// mirror buckling the shell is an inverted cap with a ridge at η = ρ² = F/π whose width
/// is fixed in η (∝ Δ^{-1/2} in ρ); the continuation follows it with the similarity
/// predictor of `membrane/guesses.rs`, which moves the ridge with F: `axisym --delta 10000`
/// takes 0.5 s of CPU, F within 3e-13 of the scipy reference bench/ref_axisym_large.jsonl
/// (before it, a 100-depth sweep reached 4 218 in 400 s). Beyond 10⁴ nothing is tested, and
/// the shallow-shell depth δ ≪ R means Δ ≪ Et/(pR): 10⁴ needs pR/(Et) ≪ 10⁻⁴ (the paper's
/// shells, pR/(Et) ≈ 5·10⁻³, leave the shallow-shell range near Δ ≈ 20; `curve` warns there).
pub const MEMBRANE_MAX_DEPTH: f64 = 1e4;

/// Check that a depth lies in (0, `max`] (`range` names it).
pub(crate) fn check_depth(delta: f64, max: f64, range: &'static str) -> Result<(), TheoryError> {
    if delta.is_finite() && delta > 0.0 && delta <= max {
        Ok(())
    } else {
        Err(TheoryError::OutOfRange {
            name: "the indentation depth Δ",
            value: delta,
            range,
        })
    }
}

/// Check Poisson's ratio ν ∈ (−1, 1/2).
pub(crate) fn check_poisson(nu: f64) -> Result<(), TheoryError> {
    if nu > -1.0 && nu < 0.5 {
        Ok(())
    } else {
        Err(TheoryError::OutOfRange {
            name: "Poisson's ratio ν",
            value: nu,
            range: "(-1, 0.5)",
        })
    }
}

/// Check a relative solver tolerance in [1e-12, 1e-2].
pub(crate) fn check_tolerance(tol: f64) -> Result<(), TheoryError> {
    if tol.is_finite() && (1e-12..=1e-2).contains(&tol) {
        Ok(())
    } else {
        Err(TheoryError::OutOfRange {
            name: "the solver tolerance tol",
            value: tol,
            range: "[1e-12, 1e-2]",
        })
    }
}

/// The collocation options of a model at tolerance `tol` with the method `method`.
pub(crate) fn solver_options(
    tol: f64,
    method: shellindent_bvp::Method,
) -> shellindent_bvp::Options {
    shellindent_bvp::Options {
        method,
        ..shellindent_bvp::Options::with_tol(tol)
    }
}

/// A theory model: parameters and tolerance held, solved at a prescribed depth or force.
pub trait Model {
    /// Its solution.
    type Solution: ModelSolution;

    /// What it is, for messages ("the membrane shell (τ = ∞)").
    fn name(&self) -> String;

    /// The relative tolerance of its solver (held by the model, not given per call).
    fn tol(&self) -> f64;

    /// Solve with `control` prescribed, from `guess` (a solution at a neighbouring depth or
    /// force, for continuation) when one is given. A model that cannot prescribe the force
    /// answers [`Control::Force`] with [`TheoryError::NotApplicable`].
    fn solve(
        &self,
        control: Control,
        guess: Option<&Self::Solution>,
    ) -> Result<Self::Solution, TheoryError>;

    /// Solve at depth Δ (the force is found).
    fn solve_depth(
        &self,
        delta: f64,
        guess: Option<&Self::Solution>,
    ) -> Result<Self::Solution, TheoryError> {
        self.solve(Control::Depth(delta), guess)
    }

    /// Solve at force F (the depth is found).
    fn solve_force(
        &self,
        force: f64,
        guess: Option<&Self::Solution>,
    ) -> Result<Self::Solution, TheoryError> {
        self.solve(Control::Force(force), guess)
    }

    /// Solve at depth Δ by continuation from the last two solutions of a sweep, `prev` (the
    /// nearer) and `older` (the one before it, when there is one). A model with a secant
    /// predictor extrapolates the state linearly in Δ through both (second-order accurate
    /// in the step, where the guess from `prev` alone is first-order), which saves Newton
    /// iterations; the default uses `prev` alone.
    fn solve_depth_after(
        &self,
        delta: f64,
        prev: &Self::Solution,
        older: Option<&Self::Solution>,
    ) -> Result<Self::Solution, TheoryError> {
        let _ = older;
        self.solve_depth(delta, Some(prev))
    }

    /// Solve at each depth in turn by continuation, with the one failure policy of
    /// [`crate::continuation::sweep`].
    fn sweep(&self, deltas: &[f64]) -> crate::continuation::Sweep<Self::Solution>
    where
        Self: Sized,
    {
        crate::continuation::sweep(self, deltas)
    }
}

/// The accessors every solution has.
pub trait ModelSolution: Clone {
    /// The depth Δ.
    fn depth(&self) -> f64;
    /// The force F.
    fn force(&self) -> f64;
    /// F/Δ.
    fn stiffness(&self) -> f64 {
        self.force() / self.depth()
    }
    /// The profiles on the solution's mesh (with the radial displacement for the model's ν).
    fn profiles(&self) -> Profiles;
    /// The minimum of the hoop stress σ_θθ over ρ > 0 and where it is attained. (In a
    /// wrinkled annulus σ_θθ = 0: the minimum is 0, at `L_I`.)
    fn hoop_minimum(&self) -> (f64, f64);
    /// The annulus `[ρ₁, ρ₂]` where the hoop stress is not tensile: where σ_θθ < 0 in an
    /// axisymmetric shell (`None` below the onset), the wrinkled annulus `[L_I, L_O]`
    /// (σ_θθ = 0) in the tension field.
    fn hoop_zone(&self) -> Option<(f64, f64)>;
    /// The solver's statistics (all zero for a closed form).
    fn stats(&self) -> &Stats;
}

/// Profiles of a solution on its mesh: ρ, Z, Z', Ψ, σ_rr, σ_θθ, U_r (SI eq. (59) [Utensile]).
/// Every column has the same length. The name of each column is the one used in CSV and
/// JSON (σ_θθ is `sigma_tt` everywhere).
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct Profiles {
    pub rho: Vec<f64>,
    pub z: Vec<f64>,
    pub slope: Vec<f64>,
    pub psi: Vec<f64>,
    pub sigma_rr: Vec<f64>,
    pub sigma_tt: Vec<f64>,
    pub u_r: Vec<f64>,
}

impl Profiles {
    /// Append one point.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn push(
        &mut self,
        rho: f64,
        z: f64,
        slope: f64,
        psi: f64,
        sigma_rr: f64,
        sigma_tt: f64,
        u_r: f64,
    ) {
        self.rho.push(rho);
        self.z.push(z);
        self.slope.push(slope);
        self.psi.push(psi);
        self.sigma_rr.push(sigma_rr);
        self.sigma_tt.push(sigma_tt);
        self.u_r.push(u_r);
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.rho.len()
    }

    /// No points.
    pub fn is_empty(&self) -> bool {
        self.rho.is_empty()
    }
}
