//! The simulation protocol: build the mesh and model from a [`SimConfig`], inflate at
//! pressure `p`, then impose the depth δ at the pole by continuation: with a point indenter
//! the pole node is moved and `F = −∂E/∂z_pole` (its reaction) is read; with a rigid
//! spherical tip of radius `a` the tip centre is put at `z_pole,inflated + a − δ` and `F` is
//! the total penalty contact force. δ is measured from the inflated state.
//!
//! Progress goes to an observer callback; the state after each converged step can be saved
//! as a small [`Checkpoint`] (JSON) and a run resumed from it.

use crate::config::{ConfigError, EdgeCondition, Geometry, SimConfig};
use crate::mesh::{Mesh, Sizing};
use crate::model::ShellModel;
use crate::shell::Material;
use crate::solver::{Newton, NewtonOptions, NewtonStats};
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
    #[error("solver failed at step {step} (depth {depth} m): {stats:?}")]
    Solver {
        /// step
        step: usize,
        /// depth reached
        depth: f64,
        /// last statistics
        stats: NewtonStats,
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
    let mut mesh = if sphere {
        Mesh::sphere_two_poles(s.radius, &sizing)
    } else {
        Mesh::cap(s.radius, m.cap_angle, &sizing, 0)
    };
    if sphere {
        // put a node of the ring next to the south pole at azimuth 0
        let k = mesh.rings.len() - 2;
        let n0 = mesh.rings[k][0];
        let az = mesh.nodes[n0][1].atan2(mesh.nodes[n0][0]);
        mesh.rotate_z(-az);
    }
    let pole = mesh.rings[0][0];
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
) -> StepResult {
    let (mut wm, mut wb) = (0.0, 0.0);
    for f in 0..model.topo.stencils.len() {
        let (a, b, _) = model.face_terms(x, f);
        wm += a;
        wb += b;
    }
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
    };
    let mut steps: Vec<StepResult>;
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
            if st.status.is_success() {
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
                    });
                }
            }
        }
        let st = last.ok_or(RunError::Linear("no inflation solve".into()))?;
        let r = step_result(&model, &x, newton.gradient(), pole, 0, 0.0, st, solves);
        steps.push(r);
        let ck = Checkpoint {
            config: cfg.clone(),
            steps: steps.clone(),
            z_inflated: x[pole_z],
            x: x.clone(),
            x_prev: None,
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
    for k in first..=n_steps {
        let d_goal = target(k);
        let mut d_done = steps.last().map(|s| s.depth).unwrap_or(0.0);
        let mut inc = d_goal - d_done;
        let mut solves = 0;
        let mut halvings = 0;
        let mut recorded = false;
        while !recorded {
            let d_try = (d_done + inc).min(d_goal);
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
            let st = newton.solve(&model, &mut xt, &opts);
            solves += 1;
            if st.status.is_success() {
                x_prev = Some(std::mem::replace(&mut x, xt));
                d_done = d_try;
                if d_done < d_goal - 1e-15 * d_goal.abs().max(1e-300) {
                    // intermediate sub-step: record it so the predictor stays consistent
                    let r = step_result(&model, &x, newton.gradient(), pole, k, d_done, st, solves);
                    steps.push(r);
                    continue;
                }
                let r = step_result(&model, &x, newton.gradient(), pole, k, d_done, st, solves);
                steps.push(r);
                recorded = true;
                let ck = Checkpoint {
                    config: cfg.clone(),
                    steps: steps.clone(),
                    z_inflated: z0,
                    x: x.clone(),
                    x_prev: x_prev.clone(),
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
    };
    Ok(RunResult {
        steps,
        model,
        x,
        checkpoint,
    })
}
