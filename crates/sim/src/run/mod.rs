//! The simulation protocol: build the mesh and model from a [`SimConfig`], inflate at
//! pressure `p`, then impose the depth δ at the pole by continuation: with a point indenter
//! the pole node is moved and `F = −∂E/∂z_pole` (its reaction) is read; with a rigid
//! spherical tip of radius `a` the tip centre is put at `z_pole,inflated + a − δ` and `F` is
//! the total penalty contact force. δ is measured from the inflated state.
//!
//! Progress goes to an observer callback; the state after each converged step can be saved
//! as a small [`Checkpoint`] (JSON) and a run resumed from it.
//!
//! * `setup`: mesh, model, boundary conditions, imperfection and initial guess;
//! * `continuation`: the whole shell's loading path: resume or inflate, then the load steps;
//! * `inflation`: the shell brought to its pressure (step 0);
//! * `loading_path`: a load step's attempts (depth, predictor, solve) and their outcomes;
//! * `onset_bracket`: the onset bracketed, bisected and its ends completed with their λ₁;
//! * `branch_switch`: an unstable equilibrium left along its critical mode;
//! * `recording`: an accepted state's tangent, eigenpairs, record and checkpoint;
//! * `mode_descent`: how far along the unstable mode a switch off the wrinkled branch goes;
//! * [`mesh_transfer`]: a run's last state carried onto another mesh of the same shell and
//!   solved there (mesh sequencing);
//! * [`respacing`]: a resumed run's recorded steps renumbered onto another `[indent]` spacing;
//! * [`sectors`]: the same path on one sector of an m-fold symmetric shell (m imposed).

mod branch_switch;
mod continuation;
mod descent_continuation;
pub use descent_continuation::Extrapolation;
mod inflation;
mod load_stepping;
mod loading_path;
pub mod mesh_transfer;
mod mode_descent;
mod onset;
mod onset_bracket;
mod predictor;
mod recording;
pub mod respacing;
pub mod sectors;
mod setup;

pub use continuation::run;
pub use setup::{
    build_model, inflation_radius_change, loaded_state, newton_options, InflatedReference,
};

use crate::config::{ConfigError, SimConfig};
use crate::model::ShellModel;
use crate::solver::NewtonStats;
use crate::stability::{Onset, Stability};
use crate::wrinkles::Measures;
use serde::{Deserialize, Serialize};

/// One converged (or failed) load step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepResult {
    /// step index (0 = inflation)
    pub step: usize,
    /// indentation depth δ \[m\]
    pub depth: f64,
    /// indentation force F \[N\]
    pub force: f64,
    /// membrane energy \[J\]
    pub membrane_energy: f64,
    /// bending energy \[J\]
    pub bending_energy: f64,
    /// enclosed (swept) volume \[m³\]
    pub volume: f64,
    /// Newton statistics of the last solve of this step
    pub stats: NewtonStats,
    /// number of Newton solves (1 + number of increment halvings)
    pub solves: usize,
    /// lowest eigenpairs of the Hessian (with `stability.track`)
    #[serde(default)]
    pub stability: Option<Stability>,
    /// dominant azimuthal number of the normal displacement (None: axisymmetric)
    #[serde(default)]
    pub wrinkle_m: Option<usize>,
    /// largest azimuthal envelope of the normal displacement over the rings \[m\]
    #[serde(default)]
    pub wrinkle_amplitude: f64,
    /// this state was reached by a perturbation along the lowest mode of an unstable
    /// equilibrium (branch switching)
    #[serde(default)]
    pub switched: bool,
    /// the paper's measurements ([`crate::wrinkles`])
    #[serde(default)]
    pub measures: Option<Measures>,
}

impl StepResult {
    /// Whether this state left the axisymmetric branch, judged against the previous state
    /// of the branch: reached by branch switching, or an azimuthal envelope above 10⁻³ of
    /// the thickness that grew by more than twice and more than 5 times faster than the
    /// depth in the logarithmic sense (`ln(A/A_prev) > 5 ln(δ/δ_prev)`). The asymmetry
    /// that the ring mesh imprints on an axisymmetric state grows like the depth (measured
    /// on a 3.5 mm ring mesh of the paper's shell: `d ln A/d ln δ ≈ 2` just below the onset),
    /// a wrinkle grows from it by a factor 3.5 over 1.8 % of the depth (rate 70); a rate
    /// criterion holds for the small steps of the bisection of the onset, a ratio of
    /// amplitudes alone would not.
    ///
    /// Also when the dominant number of the deflection jumped to the number of the previous
    /// state's lowest mode while the envelope grew more than twice as fast as the depth (the
    /// mesh's imprint has its own m; measured on a 5 mm ring mesh of the paper's shell: the
    /// imprint is m = 5 at 3e-5 m, the first wrinkled state m = 10 at 1.5e-4 m).
    pub fn left_branch(&self, prev: &StepResult, thickness: f64) -> bool {
        let ratio = self.depth / prev.depth.max(f64::MIN_POSITIVE);
        let noise = prev.wrinkle_amplitude * ratio;
        let critical = prev.stability.as_ref().and_then(|s| s.mode_m);
        let jumped = self.wrinkle_m.is_some()
            && self.wrinkle_m != prev.wrinkle_m
            && self.wrinkle_m == critical
            && self.wrinkle_amplitude > 2.0 * noise;
        let growth = self.wrinkle_amplitude / prev.wrinkle_amplitude.max(f64::MIN_POSITIVE);
        let fast = growth > 2.0 && growth.ln() > 5.0 * ratio.ln().max(0.0);
        self.switched
            || (self.wrinkle_m.is_some()
                && self.wrinkle_amplitude > 1e-3 * thickness
                && (fast || jumped))
    }
}

/// Progress events.
#[derive(Clone, Debug)]
pub enum Progress<'a> {
    /// mesh and model built
    Setup {
        /// nodes
        nodes: usize,
        /// degrees of freedom
        dofs: usize,
    },
    /// a Newton solve ended (accepted or not): what was tried and how it went
    Solve {
        /// load step
        step: usize,
        /// depth tried \[m\]
        depth: f64,
        /// what the solve was: "step", "switch" (perturbed along the lowest mode)
        kind: &'static str,
        /// its statistics
        stats: NewtonStats,
        /// lowest eigenvalue at its final state, if computed \[Pa/m\]
        lowest_eigenvalue: Option<f64>,
    },
    /// a solve cut by `solver.max_iter` whose last iterate the next attempt continues
    /// (module `descent_continuation`): no equilibrium, handed over to be looked at (how the
    /// pattern changes during a long descent); after the [`Progress::Solve`] of that solve
    Cut {
        /// load step
        step: usize,
        /// depth tried \[m\]
        depth: f64,
        /// how many solves of this load step have been cut so far (1, 2, …)
        cut: usize,
        /// the model (mesh, constraints, tip)
        model: &'a ShellModel,
        /// the cut solve's last iterate
        x: &'a [f64],
        /// where the next start was pushed along the descent (`solver.extrapolate_cuts`)
        extrapolation: Option<Extrapolation>,
    },
    /// a step converged: its result, the model and a checkpoint holding the state (save it
    /// to resume from this step; write `checkpoint.x` with [`crate::output::write_vtu`])
    Step {
        /// the step
        result: &'a StepResult,
        /// the model (mesh, constraints, tip)
        model: &'a ShellModel,
        /// the state after this step, with all results so far
        checkpoint: &'a Checkpoint,
    },
}

/// Why a run ended early.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// bad configuration
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// the solver failed at a step even after halving the increment
    #[error("solver failed at step {step} (depth {depth} m): {stats:?}{}", lowest_eigenvalue.map(|l| format!(", lowest Hessian eigenvalue {l:e} Pa/m")).unwrap_or_default())]
    Solver {
        /// step
        step: usize,
        /// depth reached
        depth: f64,
        /// last statistics (boxed: they are most of the error's size)
        stats: Box<NewtonStats>,
        /// lowest eigenvalue at the last state tried, if computed
        lowest_eigenvalue: Option<f64>,
    },
    /// at the narrowed onset bracket no perturbation along the critical mode reached a
    /// stable state
    #[error("branch switch failed at step {step} (depth {depth:e} m, lowest Hessian eigenvalue {lowest_eigenvalue:e} Pa/m): no stable state from {tries} perturbations along the critical mode (±1, ±3 × stability.switch_amplitude); last solve {:?} after {} iterations, residual {:.2e}, {} shifts", stats.status, stats.iterations, stats.residual, stats.shifts)]
    BranchSwitch {
        /// step
        step: usize,
        /// depth of the unstable state \[m\]
        depth: f64,
        /// its lowest eigenvalue \[Pa/m\]
        lowest_eigenvalue: f64,
        /// perturbations tried
        tries: usize,
        /// the last switch solve (boxed, as in `Solver`)
        stats: Box<NewtonStats>,
    },
    /// factorization set-up failed
    #[error("linear algebra: {0}")]
    Linear(String),
    /// checkpoint does not match the configuration
    #[error("checkpoint incompatible: {0}")]
    Checkpoint(String),
}

/// Saved state after a converged step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// the configuration of the run
    pub config: SimConfig,
    /// results so far
    pub steps: Vec<StepResult>,
    /// pole height after inflation
    pub z_inflated: f64,
    /// state vector (positions, then edge angles)
    pub x: Vec<f64>,
    /// previous state (for the predictor), if any
    pub x_prev: Option<Vec<f64>>,
    /// the onset of wrinkling, once found
    #[serde(default)]
    pub onset: Option<Onset>,
}

impl Checkpoint {
    /// Writes JSON, atomically (see `shellindent_files::write_atomic`).
    pub fn save(&self, path: &std::path::Path) -> std::io::Result<()> {
        let s = serde_json::to_string(self).map_err(std::io::Error::other)?;
        shellindent_files::write_atomic(path, s.as_bytes())
    }
    /// Reads JSON.
    pub fn load(path: &std::path::Path) -> std::io::Result<Self> {
        let s = std::fs::read_to_string(path)?;
        serde_json::from_str(&s).map_err(std::io::Error::other)
    }
    /// Why the last state is not a wrinkled one, if it is not: the run found no onset, or
    /// stopped before the depth where it left the axisymmetric branch (the rule of
    /// `wrinkles.csv`, [`crate::tables::wrinkled_at`]). The mesh imprint alone (an m = 5, 10
    /// pattern of ~0.05 t from the pole fan) gives an envelope "zone" at any depth, so the
    /// envelope is no evidence of wrinkles.
    pub fn not_wrinkled(&self) -> Option<String> {
        let last = self.steps.last()?;
        if crate::tables::wrinkled_at(self.onset.as_ref(), last.depth) {
            return None;
        }
        let delta = crate::tables::scales(&self.config)
            .map(|c| format!("Δ = {:.3}", c.depth_to_dimensionless(last.depth)))
            .unwrap_or_else(|| format!("δ = {:.4e} m", last.depth));
        Some(match &self.onset {
            None if self.config.stability.track => format!(
                "the run never wrinkled: no loss of stability up to its last state at {delta} (below the onset)"
            ),
            None => format!(
                "the run found no onset up to its last state at {delta}: stability tracking was off ([stability] track = false), so it cannot tell whether it wrinkled"
            ),
            Some(o) => format!(
                "the last state ({delta}) lies before the depth {:.4e} m where the run left the axisymmetric branch",
                o.beyond_depth
            ),
        })
    }
}

/// Result of a run.
#[derive(Clone, Debug)]
pub struct RunResult {
    /// per-step results, step 0 being inflation
    pub steps: Vec<StepResult>,
    /// the model (mesh, constraints)
    pub model: ShellModel,
    /// final state
    pub x: Vec<f64>,
    /// checkpoint after the last converged step
    pub checkpoint: Checkpoint,
    /// the onset of wrinkling, if the path crossed it
    pub onset: Option<Onset>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::NewtonStatus;

    fn state(depth: f64, m: usize, amplitude: f64) -> StepResult {
        StepResult {
            step: 1,
            depth,
            force: 0.0,
            membrane_energy: 0.0,
            bending_energy: 0.0,
            volume: 0.0,
            stats: NewtonStats {
                status: NewtonStatus::Converged,
                iterations: 3,
                residual: 1e-10,
                shifts: 0,
                factorizations: 3,
                stable: true,
                cg_iterations: 0,
                causes: Default::default(),
                pin_force: 0.0,
                stable_only_pinned: false,
                energy_change: 0.0,
                start_residual: 0.0,
            },
            solves: 1,
            stability: None,
            wrinkle_m: Some(m),
            wrinkle_amplitude: amplitude,
            switched: false,
            measures: None,
        }
    }

    /// The measured states of the paper's shell on the 3.5 mm ring mesh (0.2 rad cap): the
    /// mesh's imprint growing over a load step is not a wrinkle, the jump in a small step of
    /// the onset bisection is; an imprint growing like the depth in a small step is not.
    #[test]
    fn left_branch_by_growth_rate() {
        let t = 3e-4;
        let d = |delta: f64| delta * 4.7619e-3;
        // Δ 2.9988 → 3.4986: envelope 2.17e-5 → 3.02e-5 m (ln-rate 2.1): on the branch
        assert!(!state(d(3.4986), 10, 3.02e-5).left_branch(&state(d(2.9988), 10, 2.17e-5), t));
        // Δ 3.4986 → 3.5298: 3.02e-5 → 7.5e-5 m (ln-rate 100): left
        assert!(state(d(3.5298), 10, 7.5e-5).left_branch(&state(d(3.4986), 10, 3.02e-5), t));
        // the same small step with the envelope growing like the depth: on the branch
        let a = 3.02e-5 * 3.5298 / 3.4986;
        assert!(!state(d(3.5298), 10, a).left_branch(&state(d(3.4986), 10, 3.02e-5), t));
        // below 1e-3 t nothing counts
        assert!(!state(d(3.5298), 10, 2e-7).left_branch(&state(d(3.4986), 10, 1e-8), t));
    }

    /// Analysis of a run that never wrinkled says so and why (issue 10, "Bad input"): no
    /// onset with tracking on (Δ below the onset), no onset with tracking off (unknown),
    /// a last state before the depth where the run left the branch; a wrinkled one passes.
    #[test]
    fn not_wrinkled_says_why() {
        let d = |delta: f64| delta * 4.7619e-3; // ℓ_p²/R of the paper's shell, m
        let mut ck = Checkpoint {
            config: SimConfig::default(),
            steps: vec![state(0.0, 5, 1e-6), state(d(0.84), 5, 1.5e-5)],
            z_inflated: 1.0,
            x: vec![],
            x_prev: None,
            onset: None,
        };
        let why = ck.not_wrinkled().expect("not wrinkled");
        assert!(
            why.contains("never wrinkled") && why.contains("Δ = 0.840"),
            "{why}"
        );
        ck.config.stability.track = false;
        let why = ck.not_wrinkled().expect("not wrinkled");
        assert!(why.contains("track = false"), "{why}");
        ck.onset = Some(Onset {
            depth: d(3.8),
            stable_depth: d(3.75),
            stable_eigenvalue: Some(1e6),
            stable_critical_eigenvalue: None,
            beyond_depth: d(3.81),
            beyond_eigenvalue: Some(-1e7),
            m: Some(10),
            method: "interpolated".into(),
            switched: true,
        });
        let why = ck.not_wrinkled().expect("before the branch was left");
        assert!(why.contains("left the axisymmetric branch"), "{why}");
        ck.steps.push(state(d(4.0), 10, 1e-3));
        assert_eq!(ck.not_wrinkled(), None);
    }
}
