//! The one place where the package meets the library crates.
//!
//! Every call into `shellindent-theory` goes through this module and comes back as the plain
//! structs below (vectors and numbers, no Python types), so that a change of the library's
//! interface is absorbed here and nowhere else, and so that the solves can run with the GIL
//! released (everything here is `Send`). Dimensionless quantities follow the paper's SI
//! (eq. ndim:p>0): Δ = δR/ℓ_p², F = f/(pℓ_p²), ρ = r/ℓ_p, stresses in units of pR.
//!
//! Arrays of depths are solved by one continuation ([`in_depth_order`]): sorted into
//! increasing order, each solution the guess of the next, results returned in the caller's
//! order.

use shellindent_theory::asymptotics::Constants;
use shellindent_theory::bending::{BendingError, BendingShell, BendingSolution};
use shellindent_theory::energies::energies;
use shellindent_theory::membrane::{MembraneShell, MembraneSolution};
use shellindent_theory::tension_field::{TensionField, TensionFieldSolution};
use shellindent_theory::TheoryError;

/// The counters of one boundary-value solve (the solve that produced a solution).
#[derive(Debug, Clone, Default)]
pub struct Stats {
    pub status: String,
    pub nodes: usize,
    pub newton_iterations: usize,
    pub rounds: usize,
    pub factorizations: usize,
    pub max_rms_residual: f64,
    pub max_bc_residual: f64,
}

impl Stats {
    fn of(status: shellindent_bvp::Status, s: &shellindent_bvp::Stats) -> Self {
        Stats {
            status: format!("{status:?}"),
            nodes: s.nodes,
            newton_iterations: s.newton_iterations,
            rounds: s.rounds,
            factorizations: s.factorizations,
            max_rms_residual: s.max_rms_residual,
            max_bc_residual: s.max_bc_residual,
        }
    }
}

/// Why a call failed: bad input (a `ValueError` in Python) or a solver that did not converge
/// (a `ConvergenceError`), each with the library's one-line message.
#[derive(Debug, Clone)]
pub enum Failure {
    BadInput(String),
    NotConverged {
        message: String,
        /// The depth Δ of a sweep that failed, when the failure is at one.
        depth: Option<f64>,
        stats: Option<Stats>,
    },
}

impl Failure {
    fn at_depth(self, delta: f64) -> Self {
        match self {
            Failure::NotConverged { message, stats, .. } => Failure::NotConverged {
                message,
                depth: Some(delta),
                stats,
            },
            other => other,
        }
    }
}

impl From<TheoryError> for Failure {
    fn from(e: TheoryError) -> Self {
        let message = e.to_string();
        match e {
            TheoryError::OutOfRange { .. } | TheoryError::NotApplicable(_) => {
                Failure::BadInput(message)
            }
            TheoryError::NotConverged {
                status,
                iterations,
                nodes,
                residual,
                ..
            } => Failure::NotConverged {
                message,
                depth: None,
                stats: Some(Stats {
                    status: format!("{status:?}"),
                    nodes,
                    newton_iterations: iterations,
                    max_rms_residual: residual,
                    ..Stats::default()
                }),
            },
            TheoryError::Bvp(_) => Failure::NotConverged {
                message,
                depth: None,
                stats: None,
            },
        }
    }
}

impl From<BendingError> for Failure {
    fn from(e: BendingError) -> Self {
        let message = e.to_string();
        match e {
            BendingError::NotConverged { status, stats, .. } => Failure::NotConverged {
                message,
                depth: None,
                stats: Some(Stats::of(status, &stats)),
            },
            BendingError::Solver(_) => Failure::NotConverged {
                message,
                depth: None,
                stats: None,
            },
            _ => Failure::BadInput(message),
        }
    }
}

/// Profiles on a solution's mesh: ρ, Z, Z', Ψ, σ_rr, σ_θθ, U_r (SI eq. Utensile).
#[derive(Debug, Clone, Default)]
pub struct Profiles {
    pub rho: Vec<f64>,
    pub z: Vec<f64>,
    pub slope: Vec<f64>,
    pub psi: Vec<f64>,
    pub sigma_rr: Vec<f64>,
    pub sigma_tt: Vec<f64>,
    pub u_r: Vec<f64>,
}

impl From<shellindent_theory::membrane::Profiles> for Profiles {
    fn from(p: shellindent_theory::membrane::Profiles) -> Self {
        Profiles {
            rho: p.rho,
            z: p.z,
            slope: p.slope,
            psi: p.psi,
            sigma_rr: p.sigma_rr,
            sigma_tt: p.sigma_qq,
            u_r: p.u_r,
        }
    }
}

fn check_depths(deltas: &[f64]) -> Result<(), Failure> {
    match deltas.iter().find(|d| !(d.is_finite() && **d > 0.0)) {
        Some(d) => Err(Failure::BadInput(format!(
            "the indentation depth Δ = {d} is outside the accepted range (0, ∞)"
        ))),
        None => Ok(()),
    }
}

fn check_poisson(nu: f64) -> Result<(), Failure> {
    if nu > -1.0 && nu < 0.5 {
        Ok(())
    } else {
        Err(Failure::BadInput(format!(
            "Poisson's ratio ν = {nu} is outside the accepted range (-1, 0.5)"
        )))
    }
}

fn check_tau(tau: f64) -> Result<(), Failure> {
    if tau.is_finite() && tau > 0.0 {
        Ok(())
    } else {
        Err(Failure::BadInput(format!(
            "the dimensionless pressure τ = {tau} is outside the accepted range (0, ∞)"
        )))
    }
}

/// Solve at every depth of `deltas` (checked finite and > 0 first, all of them, so that bad
/// input fails before any solve) by one continuation in increasing depth: `step(Δ, previous)`
/// solves at Δ from the solution at the previous (smaller) depth. The results come back in
/// the order of `deltas`; the first depth that fails ends the sweep with its error.
pub fn in_depth_order<S: Clone>(
    deltas: &[f64],
    mut step: impl FnMut(f64, Option<&S>) -> Result<S, Failure>,
) -> Result<Vec<S>, Failure> {
    check_depths(deltas)?;
    let mut order: Vec<usize> = (0..deltas.len()).collect();
    order.sort_by(|&a, &b| deltas[a].total_cmp(&deltas[b]));
    let mut out: Vec<Option<S>> = vec![None; deltas.len()];
    let mut last: Option<S> = None;
    for &i in &order {
        let s = step(deltas[i], last.as_ref()).map_err(|e| e.at_depth(deltas[i]))?;
        out[i] = Some(s.clone());
        last = Some(s);
    }
    out.into_iter()
        .collect::<Option<Vec<S>>>()
        .ok_or_else(|| Failure::BadInput("internal: a depth was not solved".into()))
}

/// The axisymmetric shell at one depth.
#[derive(Debug, Clone)]
pub struct Axisym {
    pub delta: f64,
    pub force: f64,
    /// The minimum of σ_θθ and where it is attained.
    pub hoop_min: f64,
    pub rho_hoop_min: f64,
    /// The annulus where σ_θθ < 0, if any.
    pub compressive_zone: Option<(f64, f64)>,
    pub profiles: Profiles,
    pub stats: Stats,
}

fn membrane_point(s: &MembraneSolution, nu: f64) -> Axisym {
    let (h, r) = s.hoop_minimum();
    Axisym {
        delta: s.delta,
        force: s.force,
        hoop_min: h,
        rho_hoop_min: r,
        compressive_zone: s.compressive_zone(),
        profiles: s.profiles(nu).into(),
        stats: Stats::of(s.bvp.status, &s.bvp.stats),
    }
}

/// The annulus where σ_θθ < 0 in a solution of the model with bending, from its mesh, ends
/// refined by bisection on the interpolant. (The library computes this zone for the
/// membrane model only; issue 9 moves it into the library for every model.)
fn bending_zone(s: &BendingSolution) -> Option<(f64, f64)> {
    if s.min_hoop_stress >= 0.0 {
        return None;
    }
    let hoop = |r: f64| s.eval(r)[3];
    let i = s.sigma_tt.iter().position(|&v| v < 0.0)?;
    let j = s.sigma_tt.iter().rposition(|&v| v < 0.0)?;
    let root = |mut pos: f64, mut neg: f64| {
        for _ in 0..100 {
            let mid = 0.5 * (pos + neg);
            if hoop(mid) < 0.0 {
                neg = mid;
            } else {
                pos = mid;
            }
        }
        0.5 * (pos + neg)
    };
    let lo = if i > 0 {
        root(s.rho[i - 1], s.rho[i])
    } else {
        s.rho[0]
    };
    let hi = if j + 1 < s.rho.len() {
        root(s.rho[j + 1], s.rho[j])
    } else {
        s.rho[j]
    };
    Some((lo, hi))
}

fn bending_point(s: &BendingSolution) -> Axisym {
    Axisym {
        delta: s.delta,
        force: s.force,
        hoop_min: s.min_hoop_stress,
        rho_hoop_min: s.min_hoop_at,
        compressive_zone: bending_zone(s),
        profiles: Profiles {
            rho: s.rho.clone(),
            z: s.z.clone(),
            slope: s.slope.clone(),
            psi: s.psi.clone(),
            sigma_rr: s.sigma_rr.clone(),
            sigma_tt: s.sigma_tt.clone(),
            u_r: s.u_r.clone(),
        },
        stats: Stats::of(s.status, &s.stats),
    }
}

/// The tolerance of the bending model's solves (the program's).
const BENDING_TOL: f64 = 1e-6;

/// The axisymmetric shell at each depth: the membrane model (τ = ∞) when `tau` is `None`,
/// the model with bending otherwise.
pub fn axisym(deltas: &[f64], tau: Option<f64>, nu: f64) -> Result<Vec<Axisym>, Failure> {
    check_poisson(nu)?;
    match tau {
        None => {
            let model = MembraneShell::default();
            let sols = in_depth_order(deltas, |d, prev: Option<&MembraneSolution>| {
                Ok(model.solve_depth(d, prev)?)
            })?;
            Ok(sols.iter().map(|s| membrane_point(s, nu)).collect())
        }
        Some(tau) => {
            check_tau(tau)?;
            let model = BendingShell::new(tau, nu)?;
            let sols = in_depth_order(deltas, |d, prev: Option<&BendingSolution>| {
                Ok(model.solve_depth(d, prev, BENDING_TOL)?)
            })?;
            Ok(sols.iter().map(bending_point).collect())
        }
    }
}

/// The onset of hoop compression in the axisymmetric shell: Δ_c, ρ_c, F(Δ_c).
#[derive(Debug, Clone)]
pub struct Onset {
    pub delta_c: f64,
    pub rho_c: f64,
    pub force_c: f64,
}

/// The onset, membrane (τ = ∞, `tau` `None`) or with bending.
pub fn onset(tau: Option<f64>, nu: f64) -> Result<Onset, Failure> {
    check_poisson(nu)?;
    match tau {
        None => {
            let o = MembraneShell::default().onset(1e-10)?;
            Ok(Onset {
                delta_c: o.delta_c,
                rho_c: o.rho_c,
                force_c: o.force_c,
            })
        }
        Some(tau) => {
            check_tau(tau)?;
            let s = BendingShell::new(tau, nu)?.compression_onset(1e-8)?;
            Ok(Onset {
                delta_c: s.delta,
                rho_c: s.min_hoop_at,
                force_c: s.force,
            })
        }
    }
}

/// The wrinkled shell in tension-field theory at one depth.
#[derive(Debug, Clone)]
pub struct TensionFieldPoint {
    pub delta: f64,
    pub force: f64,
    pub c: f64,
    pub l_inner: f64,
    pub l_outer: f64,
    pub profiles: Profiles,
    pub stats: Stats,
}

/// Points of the wrinkled annulus in the profiles of the tension field.
const ANNULUS_POINTS: usize = 200;

fn tension_field_solutions(deltas: &[f64]) -> Result<Vec<TensionFieldSolution>, Failure> {
    let model = TensionField::default();
    in_depth_order(deltas, |d, prev: Option<&TensionFieldSolution>| {
        Ok(model.solve_depth(d, prev)?)
    })
}

/// The tension-field shell at each depth (all above the onset Δ_c ≈ 2.52).
pub fn tension_field(deltas: &[f64], nu: f64) -> Result<Vec<TensionFieldPoint>, Failure> {
    check_poisson(nu)?;
    let sols = tension_field_solutions(deltas)?;
    Ok(sols
        .iter()
        .map(|s| TensionFieldPoint {
            delta: s.delta,
            force: s.force,
            c: s.c,
            l_inner: s.l_inner,
            l_outer: s.l_outer,
            profiles: s.profiles(nu, ANNULUS_POINTS).into(),
            stats: Stats::of(s.bvp.status, &s.bvp.stats),
        })
        .collect())
}

/// The force at one depth of the tension field, cold, for the overhead benchmark.
pub fn tension_field_force(delta: f64) -> Result<f64, Failure> {
    check_depths(&[delta])?;
    Ok(TensionField::default().solve_depth(delta, None)?.force)
}

/// Energies of the wrinkled shell and the wrinkle number at one depth.
#[derive(Debug, Clone)]
pub struct Wrinkles {
    pub delta: f64,
    pub force: f64,
    pub l_inner: f64,
    pub l_outer: f64,
    pub gas_work: f64,
    pub gas_work_over_delta2: f64,
    pub strain: f64,
    pub strain_annulus: f64,
    pub stretch_wrinkles: f64,
    pub bend_wrinkles: f64,
    pub wrinkle_number: f64,
    pub scaling_prefactor: f64,
}

/// Energies and the wrinkle number at each depth, for dimensionless pressure τ.
pub fn wrinkles(deltas: &[f64], tau: f64, nu: f64) -> Result<Vec<Wrinkles>, Failure> {
    check_tau(tau)?;
    check_poisson(nu)?;
    let sols = tension_field_solutions(deltas)?;
    sols.iter()
        .map(|s| {
            let e = energies(s, tau, nu)?;
            Ok(Wrinkles {
                delta: s.delta,
                force: s.force,
                l_inner: s.l_inner,
                l_outer: s.l_outer,
                gas_work: e.gas,
                gas_work_over_delta2: e.gas_over_delta_squared,
                strain: e.strain,
                strain_annulus: e.strain_annulus,
                stretch_wrinkles: e.stretch_at_optimum,
                bend_wrinkles: e.bend_at_optimum,
                wrinkle_number: e.wrinkle_number,
                scaling_prefactor: e.scaling_prefactor,
            })
        })
        .collect()
}

/// The constants of the large-indentation limit.
pub fn constants() -> Constants {
    Constants::compute()
}
