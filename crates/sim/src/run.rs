//! The simulation protocol: build the mesh and model from a [`SimConfig`], inflate at
//! pressure `p`, then impose the depth δ at the pole by continuation: with a point indenter
//! the pole node is moved and `F = −∂E/∂z_pole` (its reaction) is read; with a rigid
//! spherical tip of radius `a` the tip centre is put at `z_pole,inflated + a − δ` and `F` is
//! the total penalty contact force. δ is measured from the inflated state.
//!
//! Progress goes to an observer callback; the state after each converged step can be saved
//! as a small [`Checkpoint`] (JSON) and a run resumed from it.

use crate::config::{ConfigError, EdgeCondition, Geometry, ImperfectionConfig, SimConfig};
use crate::mesh::{Mesh, Sizing};
use crate::model::ShellModel;
use crate::modes::lumped_metric;
use crate::shell::Material;
use crate::solver::{Newton, NewtonOptions, NewtonStats, NewtonStatus};
use crate::stability::{analyse, crossing, scaled_mode, Onset, Stability};
use crate::wrinkles::{measure, Measures};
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
    /// the thickness that grew more than 5 times faster than the depth (the asymmetry that
    /// the ring mesh imprints on an axisymmetric state grows in proportion to the depth).
    ///
    /// Also when the dominant number of the deflection jumped to the number of the previous
    /// state's lowest mode while the envelope grew more than twice as fast as the depth (the
    /// mesh's imprint has its own m; measured on a 5 mm ring mesh of the paper's shell: the
    /// imprint is m = 5 at 3e-5 m, the first wrinkled state m = 10 at 1.5e-4 m).
    pub fn left_branch(&self, prev: &StepResult, thickness: f64) -> bool {
        let noise = prev.wrinkle_amplitude * self.depth / prev.depth.max(f64::MIN_POSITIVE);
        let critical = prev.stability.as_ref().and_then(|s| s.mode_m);
        let jumped = self.wrinkle_m.is_some()
            && self.wrinkle_m != prev.wrinkle_m
            && self.wrinkle_m == critical
            && self.wrinkle_amplitude > 2.0 * noise;
        self.switched
            || (self.wrinkle_m.is_some()
                && self.wrinkle_amplitude > 1e-3 * thickness
                && (self.wrinkle_amplitude > 5.0 * noise || jumped))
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
        /// last statistics
        stats: NewtonStats,
        /// lowest eigenvalue at the last state tried, if computed
        lowest_eigenvalue: Option<f64>,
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

/// The uniform-inflation radius change of membrane theory, ΔR = pR²(1−ν)/(2Et)
/// (e.g. Timoshenko & Woinowsky-Krieger, *Theory of plates and shells*, §105).
pub fn inflation_radius_change(mat: &Material, radius: f64, pressure: f64) -> f64 {
    pressure * radius * radius * (1.0 - mat.poisson) / (2.0 * mat.young * mat.thickness)
}

/// Builds mesh and model with boundary conditions (the pole left free).
pub fn build_model(cfg: &SimConfig) -> Result<(ShellModel, usize, Vec<f64>), RunError> {
    cfg.validate()?;
    let s = &cfg.shell;
    let mat = Material {
        young: s.young,
        poisson: s.poisson,
        thickness: s.thickness,
    };
    let m = &cfg.mesh;
    let sizing = Sizing {
        h_min: m.h_min,
        h_max: m.h_max,
        r_fine: m.r_fine,
        growth: m.growth,
    };
    let sphere = m.geometry == Geometry::Sphere || m.cap_angle >= std::f64::consts::PI - 1e-9;
    let wrinkle = crate::wrinkle_mesh::wrinkle_sizing(cfg);
    let size: &dyn crate::mesh::SizeFunction = match &wrinkle {
        Some((w, _)) => w,
        None => &sizing,
    };
    let mut mesh = if sphere {
        Mesh::sphere_two_poles_sized(s.radius, size, m.ring_jitter)
    } else {
        Mesh::cap_sized(s.radius, m.cap_angle, size, 0, m.ring_jitter)
    };
    if sphere {
        // put a node of the ring next to the south pole at azimuth 0
        let k = mesh.rings.len() - 2;
        let n0 = mesh.rings[k][0];
        let az = mesh.nodes[n0][1].atan2(mesh.nodes[n0][0]);
        mesh.rotate_z(-az);
    }
    let pole = mesh.rings[0][0];
    apply_imperfection(&mut mesh, &cfg.imperfection);
    let mut model = ShellModel::new(mesh, mat, s.pressure);
    let mut x = model.x_ref.clone();
    // initial guess: the uniformly inflated sphere (membrane theory)
    let eps = inflation_radius_change(&mat, s.radius, s.pressure) / s.radius;
    if sphere {
        let sp = *model
            .mesh
            .rings
            .last()
            .and_then(|r| r.first())
            .unwrap_or(&0);
        let k = model.mesh.rings.len() - 2;
        let n0 = model.mesh.rings[k][0];
        for c in 0..3 {
            model.fixed[3 * sp + c] = true;
        }
        model.fixed[3 * n0 + 1] = true;
        model.fixed[3 * pole] = true;
        model.fixed[3 * pole + 1] = true;
        // expand about the centre and translate so that the south pole stays put
        for i in 0..model.n_nodes() {
            for c in 0..3 {
                x[3 * i + c] *= 1.0 + eps;
            }
            x[3 * i + 2] += eps * s.radius;
        }
    } else {
        let e = model.mesh.edge_ring();
        match m.edge {
            EdgeCondition::Clamped => model.clamp_ring(e),
            EdgeCondition::Pinned => model.pin_ring(e),
            EdgeCondition::Free => {}
        }
        if m.edge != EdgeCondition::Free {
            model.fixed[3 * pole] = true;
            model.fixed[3 * pole + 1] = true;
        }
        if m.edge_follows_inflation || m.edge == EdgeCondition::Free {
            for v in x.iter_mut().take(3 * model.n_nodes()) {
                *v *= 1.0 + eps;
            }
        }
    }
    Ok((model, pole, x))
}

fn force_scale(cfg: &SimConfig) -> f64 {
    let s = &cfg.shell;
    if s.pressure > 0.0 {
        s.pressure * s.radius * s.radius
    } else {
        s.young * s.thickness * s.thickness
    }
}

/// The uniformly inflated sphere that deflections are measured from.
#[derive(Clone, Copy, Debug)]
pub struct InflatedReference {
    /// membrane inflation strain ε = pR(1−ν)/(2Et)
    pub strain: f64,
    /// rigid lift of a whole sphere resting on its south pole \[m\]
    pub lift: f64,
    /// volume after inflation \[m³\] (NaN before it is known)
    pub volume: f64,
}

impl InflatedReference {
    /// The reference of a configuration, with the volume after inflation.
    pub fn new(cfg: &SimConfig, volume: f64) -> Self {
        let s = &cfg.shell;
        let mat = Material {
            young: s.young,
            poisson: s.poisson,
            thickness: s.thickness,
        };
        let strain = inflation_radius_change(&mat, s.radius, s.pressure) / s.radius;
        let sphere = cfg.mesh.geometry == Geometry::Sphere
            || cfg.mesh.cap_angle >= std::f64::consts::PI - 1e-9;
        InflatedReference {
            strain,
            lift: if sphere { strain * s.radius } else { 0.0 },
            volume,
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn step_result(
    model: &ShellModel,
    x: &[f64],
    grad: &[f64],
    pole: usize,
    step: usize,
    depth: f64,
    stats: NewtonStats,
    solves: usize,
    reference: &InflatedReference,
) -> StepResult {
    let (mut wm, mut wb) = (0.0, 0.0);
    for f in 0..model.topo.stencils.len() {
        let (a, b, _) = model.face_terms(x, f);
        wm += a;
        wb += b;
    }
    let volume = if reference.volume.is_finite() {
        reference.volume
    } else {
        model.volume(x)
    };
    let (measures, _) = measure(model, x, reference.strain, reference.lift, volume);
    let wrinkle_m = measures.m;
    let wrinkle_amplitude = measures.amplitude;
    StepResult {
        step,
        depth,
        force: match &model.tip {
            Some(tip) => tip.force(x),
            None => -grad[3 * pole + 2],
        },
        membrane_energy: wm,
        bending_energy: wb,
        volume: model.volume(x),
        stats,
        solves,
        stability: None,
        wrinkle_m,
        wrinkle_amplitude,
        switched: false,
        measures: Some(measures),
    }
}

/// Applies the configured imperfection to the reference sphere (see [`ImperfectionConfig`]).
fn apply_imperfection(mesh: &mut Mesh, im: &ImperfectionConfig) {
    if im.amplitude == 0.0 {
        return;
    }
    let r = mesh.radius;
    for p in &mut mesh.nodes {
        let s = r * (p[2] / r).clamp(-1.0, 1.0).acos();
        let phi = p[1].atan2(p[0]);
        let w = im.amplitude
            * (im.m as f64 * phi).cos()
            * (-((s - im.centre) / im.width).powi(2)).exp();
        let k = 1.0 + w / r;
        for c in p.iter_mut() {
            *c *= k;
        }
    }
}

/// `dx/dδ` at the converged state `x` with the pole prescribed: `H_ff t_f = −∂g_f/∂δ`, the
/// right-hand side by a forward difference of the gradient (a predictor only).
fn first_step_tangent(
    model: &ShellModel,
    newton: &mut Newton,
    x: &[f64],
    pole_z: usize,
    eps: f64,
) -> Option<Vec<f64>> {
    let n = x.len();
    let mut g0 = vec![0.0; n];
    let mut h = vec![0.0; model.pattern.nnz()];
    model.assemble(x, &mut g0, &mut h);
    if !newton.fact.factorize(model, &h) {
        return None;
    }
    let mut xp = x.to_vec();
    xp[pole_z] -= eps;
    let mut g1 = vec![0.0; n];
    model.assemble(&xp, &mut g1, &mut h);
    let mut t: Vec<f64> = (0..n)
        .map(|d| {
            if model.fixed[d] {
                0.0
            } else {
                -(g1[d] - g0[d]) / eps
            }
        })
        .collect();
    newton.fact.solve(&mut t);
    for (d, v) in t.iter_mut().enumerate() {
        if model.fixed[d] || !v.is_finite() {
            *v = 0.0;
        }
    }
    Some(t)
}

/// Runs inflation and indentation; `resume` continues from a checkpoint of the same
/// configuration. The observer sees every converged step.
pub fn run(
    cfg: &SimConfig,
    resume: Option<Checkpoint>,
    observer: &mut dyn FnMut(Progress<'_>),
) -> Result<RunResult, RunError> {
    let (mut model, pole, mut x) = build_model(cfg)?;
    observer(Progress::Setup {
        nodes: model.n_nodes(),
        dofs: model.ndof(),
    });
    let mut newton = Newton::new(&model).map_err(RunError::Linear)?;
    let moment_arm = cfg.mesh.h_min;
    let opts = NewtonOptions {
        force_scale: force_scale(cfg),
        rtol: cfg.solver.rtol,
        moment_arm,
        max_iter: cfg.solver.max_iter,
        stagnation_tol: cfg.solver.stagnation_rtol,
        follow_saddle: false,
    };
    let mut steps: Vec<StepResult>;
    let mut onset_found: Option<Onset> = None;
    let z0;
    let mut x_prev: Option<Vec<f64>> = None;
    let pole_z = 3 * pole + 2;
    let point = cfg.indent.tip_radius == 0.0;
    let tip_radius = cfg.indent.tip_radius;
    let tip_stiffness = cfg.indent.tip_penalty * cfg.shell.young * cfg.shell.thickness;
    if let Some(ck) = resume {
        if ck.config != *cfg {
            return Err(RunError::Checkpoint("configuration differs".into()));
        }
        if ck.x.len() != x.len() {
            return Err(RunError::Checkpoint(format!(
                "state has {} values, model {}",
                ck.x.len(),
                x.len()
            )));
        }
        x = ck.x;
        x_prev = ck.x_prev;
        steps = ck.steps;
        onset_found = ck.onset;
        z0 = ck.z_inflated;
        model.fixed[pole_z] = point;
    } else {
        steps = Vec::new();
        // inflation, pressure ramped by halving if needed
        let p_full = model.pressure;
        let mut p_done = 0.0;
        let mut dp = p_full;
        let mut solves = 0;
        let mut last = None;
        while p_done < p_full || solves == 0 {
            let trial_p = (p_done + dp).min(p_full);
            model.pressure = trial_p;
            let mut xt = x.clone();
            let st = newton.solve(&model, &mut xt, &opts);
            solves += 1;
            if st.status.is_success() || st.at_stable_equilibrium() {
                x = xt;
                p_done = trial_p;
                last = Some(st);
                if p_full == 0.0 {
                    break;
                }
            } else {
                dp *= 0.5;
                if solves > 4 * cfg.solver.max_halvings + 4 {
                    return Err(RunError::Solver {
                        step: 0,
                        depth: 0.0,
                        stats: st,
                        lowest_eigenvalue: None,
                    });
                }
            }
        }
        let st = last.ok_or(RunError::Linear("no inflation solve".into()))?;
        let reference = InflatedReference::new(cfg, f64::NAN);
        let r = step_result(
            &model,
            &x,
            newton.gradient(),
            pole,
            0,
            0.0,
            st,
            solves,
            &reference,
        );
        steps.push(r);
        let ck = Checkpoint {
            config: cfg.clone(),
            steps: steps.clone(),
            z_inflated: x[pole_z],
            x: x.clone(),
            x_prev: None,
            onset: None,
        };
        observer(Progress::Step {
            result: &steps[steps.len() - 1],
            model: &model,
            checkpoint: &ck,
        });
        z0 = x[pole_z];
        model.fixed[pole_z] = point;
    }
    // tangent predictor for the first indentation step (no history for the secant yet)
    let tangent = if point && x_prev.is_none() {
        first_step_tangent(&model, &mut newton, &x, pole_z, 1e-3 * cfg.mesh.h_min)
    } else {
        None
    };
    let n_steps = cfg.indent.steps;
    let target = |k: usize| cfg.indent.depth * k as f64 / n_steps as f64;
    let first = steps.last().map(|s| s.step + 1).unwrap_or(1);
    let reference =
        InflatedReference::new(cfg, steps.first().map(|s| s.volume).unwrap_or(f64::NAN));
    let sc = &cfg.stability;
    let metric = lumped_metric(&model);
    let thickness = cfg.shell.thickness;
    let switch_amplitude = sc.switch_amplitude * thickness;
    // stability of the last state (for a fresh run: the inflated state)
    if sc.track {
        if let Some(last) = steps.last_mut() {
            if last.stability.is_none() {
                let mut g = vec![0.0; x.len()];
                let mut h = vec![0.0; model.pattern.nnz()];
                model.assemble(&x, &mut g, &mut h);
                if let Ok((stab, _)) = analyse(&model, &mut newton.fact, &h, &metric, sc.eigenpairs)
                {
                    last.stability = Some(stab);
                }
            }
        }
    }
    // an unstable state of the axisymmetric branch seen beyond the last stable one: (δ, λ₁)
    let mut beyond: Option<(f64, f64)> = None;
    for k in first..=n_steps {
        let d_goal = target(k);
        let mut d_done = steps.last().map(|s| s.depth).unwrap_or(0.0);
        let mut inc = d_goal - d_done;
        let mut solves = 0;
        let mut halvings = 0;
        let mut bisections = 0;
        let mut recorded = false;
        while !recorded {
            // bisection of the onset bracket [last stable, first unstable state of the branch]
            let bracket = beyond.filter(|b| sc.track && onset_found.is_none() && b.0 > d_done);
            let d_try = match bracket {
                Some((db, _)) if db - d_done <= sc.onset_resolution * db => db,
                Some((db, _)) => 0.5 * (d_done + db),
                None => (d_done + inc).min(d_goal),
            };
            let mut xt = x.clone();
            if let (None, Some(tg)) = (&x_prev, &tangent) {
                for d in 0..xt.len() {
                    if !model.fixed[d] {
                        xt[d] += (d_try - d_done) * tg[d];
                    }
                }
            }
            if let Some(xp) = &x_prev {
                // secant predictor from the last two converged states
                let prev_d = steps.len().checked_sub(2).map(|i| steps[i].depth);
                if let Some(pd) = prev_d {
                    let span = d_done - pd;
                    if span > 0.0 {
                        let a = (d_try - d_done) / span;
                        for d in 0..xt.len() {
                            if !model.fixed[d] {
                                xt[d] += a * (x[d] - xp[d]);
                            }
                        }
                    }
                }
            }
            if point {
                xt[pole_z] = z0 - d_try;
            } else {
                model.tip = Some(crate::model::Tip {
                    centre: [0.0, 0.0, z0 + tip_radius - d_try],
                    radius: tip_radius,
                    stiffness: tip_stiffness,
                });
            }
            // before the onset follow the axisymmetric branch even where it is unstable, so
            // that the loss of stability is seen (and not stumbled over)
            let follow = NewtonOptions {
                follow_saddle: sc.track && onset_found.is_none(),
                ..opts
            };
            let predictor = follow.follow_saddle.then(|| xt.clone());
            let mut st = newton.solve(&model, &mut xt, &follow);
            solves += 1;
            if let (false, Some(p)) = (st.status.is_success(), predictor) {
                // the pure Newton steps diverged (far from any equilibrium): descend instead
                xt = p;
                st = newton.solve(&model, &mut xt, &opts);
                solves += 1;
            }
            let mut report = |kind, stats, lowest| {
                observer(Progress::Solve {
                    step: k,
                    depth: d_try,
                    kind,
                    stats,
                    lowest_eigenvalue: lowest,
                })
            };
            let mut switched = false;
            let mut stability: Option<Stability> = None;
            let mut accepted = st.at_stable_equilibrium();
            let near_equilibrium = matches!(
                st.status,
                NewtonStatus::Converged | NewtonStatus::Stagnated | NewtonStatus::MaxIterations
            );
            if accepted || !sc.track || !near_equilibrium {
                report("step", st, None);
            }
            if !accepted && sc.track && near_equilibrium {
                // is this (beside) an unstable equilibrium? its lowest mode says where to go
                let mut g = vec![0.0; xt.len()];
                let mut h = vec![0.0; model.pattern.nnz()];
                model.assemble(&xt, &mut g, &mut h);
                let analysis = analyse(&model, &mut newton.fact, &h, &metric, sc.eigenpairs);
                if analysis.is_err() {
                    report("step (eigen-solve failed)", st, None);
                }
                if let Ok((stab, ep)) = analysis {
                    let lowest = stab.lowest();
                    report("step", st, Some(lowest));
                    let on_branch = onset_found.is_none();
                    if lowest < 0.0 && on_branch && st.status.is_success() {
                        beyond = Some((d_try, lowest));
                    }
                    let narrow = (d_try - d_done) <= sc.onset_resolution * d_try;
                    if lowest < 0.0 && on_branch && !narrow && bisections < 40 {
                        // narrow the bracket of the onset before switching
                        bisections += 1;
                        continue;
                    }
                    if lowest < 0.0 && sc.switch_branch {
                        let v = scaled_mode(&model, &ep.vectors[0], switch_amplitude);
                        let mut xs = xt.clone();
                        for d in 0..xs.len() {
                            if !model.fixed[d] {
                                xs[d] += v[d];
                            }
                        }
                        let st2 = newton.solve(&model, &mut xs, &opts);
                        solves += 1;
                        report("switch", st2, None);
                        if st2.at_stable_equilibrium() {
                            xt = xs;
                            st = st2;
                            accepted = true;
                            switched = true;
                        }
                    }
                    if !accepted {
                        stability = Some(stab);
                    }
                }
            }
            if accepted {
                if sc.track {
                    let h = newton.hessian().to_vec();
                    if let Ok((stab, _)) =
                        analyse(&model, &mut newton.fact, &h, &metric, sc.eigenpairs)
                    {
                        stability = Some(stab);
                    }
                }
                x_prev = Some(std::mem::replace(&mut x, xt));
                d_done = d_try;
                let mut r = step_result(
                    &model,
                    &x,
                    newton.gradient(),
                    pole,
                    k,
                    d_done,
                    st,
                    solves,
                    &reference,
                );
                r.stability = stability;
                r.switched = switched;
                let left = steps.last().is_some_and(|p| r.left_branch(p, thickness));
                let onset = if onset_found.is_none() && left {
                    Some(locate_onset(&steps, beyond, &r))
                } else {
                    None
                };
                steps.push(r);
                if let Some(o) = onset {
                    onset_found = Some(o);
                }
                if d_done < d_goal - 1e-15 * d_goal.abs().max(1e-300) {
                    // intermediate sub-step: record it so the predictor stays consistent
                    continue;
                }
                recorded = true;
                let ck = Checkpoint {
                    config: cfg.clone(),
                    steps: steps.clone(),
                    z_inflated: z0,
                    x: x.clone(),
                    x_prev: x_prev.clone(),
                    onset: onset_found.clone(),
                };
                observer(Progress::Step {
                    result: &steps[steps.len() - 1],
                    model: &model,
                    checkpoint: &ck,
                });
            } else {
                halvings += 1;
                inc *= 0.5;
                if halvings > cfg.solver.max_halvings {
                    return Err(RunError::Solver {
                        step: k,
                        depth: d_done,
                        stats: st,
                        lowest_eigenvalue: stability.map(|s| s.lowest()),
                    });
                }
            }
        }
    }
    let checkpoint = Checkpoint {
        config: cfg.clone(),
        steps: steps.clone(),
        z_inflated: z0,
        x: x.clone(),
        x_prev,
        onset: onset_found.clone(),
    };
    Ok(RunResult {
        steps,
        model,
        x,
        checkpoint,
        onset: onset_found,
    })
}

/// The onset from the stable steps before the first wrinkled state `r` (see
/// [`crate::stability`]): interpolated if an unstable state of the branch was solved beyond
/// the last stable one, extrapolated from the last two stable states otherwise.
fn locate_onset(steps: &[StepResult], beyond: Option<(f64, f64)>, r: &StepResult) -> Onset {
    let stable: Vec<(f64, f64)> = steps
        .iter()
        .filter(|s| s.step > 0)
        .filter_map(|s| s.stability.as_ref().map(|st| (s.depth, st.lowest())))
        .filter(|(_, l)| *l > 0.0)
        .collect();
    let last = stable.last().copied().unwrap_or((0.0, 0.0));
    let m = r.wrinkle_m;
    let (depth, method) = match (beyond, stable.len()) {
        (Some(b), _) if b.0 > last.0 => (crossing(last, b), "interpolated"),
        (_, n) if n >= 2 => (crossing(stable[n - 2], last), "extrapolated"),
        _ => (0.5 * (last.0 + r.depth), "midpoint"),
    };
    Onset {
        depth,
        stable_depth: last.0,
        stable_eigenvalue: (last.0 > 0.0).then_some(last.1),
        beyond_depth: beyond.map(|b| b.0).unwrap_or(r.depth),
        beyond_eigenvalue: beyond.map(|b| b.1),
        m,
        method: method.into(),
        switched: r.switched,
    }
}
