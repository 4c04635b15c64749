//! The models of `shellindent-theory`. Dimensionless quantities follow the paper's SI
//! (eq. ndim:p>0): Δ = δR/ℓ_p², F = f/(pℓ_p²), ρ = r/ℓ_p, stresses in units of pR.
//!
//! Arrays of depths are solved by one continuation ([`sweep_in_order`]): sorted into
//! increasing order and swept by the library's continuation driver (each solution the guess
//! of the next; the first depth that fails ends the sweep), results returned in the
//! caller's order.

use super::{check_depths, check_poisson, check_tau, increasing, unsort, Failure, Stats};
use shellindent_theory::asymptotics::Constants;
use shellindent_theory::bending::BendingShell;
use shellindent_theory::curve::force_curve;
use shellindent_theory::energies::energies;
use shellindent_theory::membrane::MembraneShell;
use shellindent_theory::tension_field::{TensionField, TensionFieldSolution};
use shellindent_theory::{Model, ModelSolution, Scales, Shell};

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

impl From<shellindent_theory::Profiles> for Profiles {
    fn from(p: shellindent_theory::Profiles) -> Self {
        Profiles {
            rho: p.rho,
            z: p.z,
            slope: p.slope,
            psi: p.psi,
            sigma_rr: p.sigma_rr,
            sigma_tt: p.sigma_tt,
            u_r: p.u_r,
        }
    }
}

/// Solve `model` at every depth of `deltas` (checked finite and > 0 first, all of them, so
/// that bad input fails before any solve) by one continuation in increasing depth, the
/// library's [`Model::sweep`]; the results in the order of `deltas`. The first depth that
/// fails ends the sweep with its error, which names that depth.
pub fn sweep_in_order<M: Model>(model: &M, deltas: &[f64]) -> Result<Vec<M::Solution>, Failure> {
    check_depths(deltas)?;
    let order = increasing(deltas);
    let sorted: Vec<f64> = order.iter().map(|&i| deltas[i]).collect();
    let sweep = model.sweep(&sorted);
    if let Some((d, e)) = sweep.failure {
        return Err(Failure::from(e).at_depth(d));
    }
    unsort(&order, sweep.solutions)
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

fn axisym_point<S: ModelSolution>(s: &S) -> Axisym {
    let (h, r) = s.hoop_minimum();
    Axisym {
        delta: s.depth(),
        force: s.force(),
        hoop_min: h,
        rho_hoop_min: r,
        compressive_zone: s.hoop_zone(),
        profiles: s.profiles().into(),
        stats: Stats::of_solution(s.stats()),
    }
}

/// The axisymmetric shell at each depth: the membrane model (τ = ∞) when `tau` is `None`,
/// the model with bending otherwise (the library's default tolerance, 1e-6, as the program).
pub fn axisym(deltas: &[f64], tau: Option<f64>, nu: f64) -> Result<Vec<Axisym>, Failure> {
    check_poisson(nu)?;
    match tau {
        None => {
            let model = MembraneShell {
                nu,
                ..MembraneShell::default()
            };
            Ok(sweep_in_order(&model, deltas)?
                .iter()
                .map(axisym_point)
                .collect())
        }
        Some(tau) => {
            check_tau(tau)?;
            let model = BendingShell::new(tau, nu)?;
            Ok(sweep_in_order(&model, deltas)?
                .iter()
                .map(axisym_point)
                .collect())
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

/// The onset, membrane (τ = ∞, `tau` `None`) or with bending, at the program's tolerances.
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
            let o = BendingShell::new(tau, nu)?.with_tol(1e-8)?.onset(1e-10)?;
            Ok(Onset {
                delta_c: o.delta_c,
                rho_c: o.rho_c,
                force_c: o.force_c,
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

/// Points of the wrinkled annulus in the profiles of the tension field (the program's).
const ANNULUS_POINTS: usize = 200;

fn tension_field_solutions(deltas: &[f64], nu: f64) -> Result<Vec<TensionFieldSolution>, Failure> {
    let model = TensionField {
        nu,
        ..TensionField::default()
    };
    sweep_in_order(&model, deltas)
}

/// The tension-field shell at each depth (all above the onset Δ_c ≈ 2.52).
pub fn tension_field(deltas: &[f64], nu: f64) -> Result<Vec<TensionFieldPoint>, Failure> {
    check_poisson(nu)?;
    let sols = tension_field_solutions(deltas, nu)?;
    Ok(sols
        .iter()
        .map(|s| TensionFieldPoint {
            delta: s.delta,
            force: s.force,
            c: s.c,
            l_inner: s.l_inner,
            l_outer: s.l_outer,
            profiles: s.profiles_with(nu, ANNULUS_POINTS).into(),
            stats: Stats::of_solution(&s.bvp.stats),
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
    let sols = tension_field_solutions(deltas, nu)?;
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

/// One point of the force curve of a physical shell, in SI units.
#[derive(Debug, Clone)]
pub struct CurvePoint {
    /// δ (m).
    pub depth: f64,
    /// Δ = δR/ℓ_p².
    pub delta: f64,
    /// f (N).
    pub force: f64,
    /// The regime's name (`linear`, `axisymmetric`, `wrinkled`, `wrinkled (onset)`,
    /// `isometry`).
    pub regime: &'static str,
    /// The wrinkled annulus (m), tension field only.
    pub l_inner: Option<f64>,
    pub l_outer: Option<f64>,
    /// The wrinkle number m* (not rounded), tension field only.
    pub wrinkle_number: Option<f64>,
}

/// The force curve of a physical shell and what decided it.
#[derive(Debug, Clone)]
pub struct Curve {
    pub points: Vec<CurvePoint>,
    pub scales: Scales,
    /// k(τ) pR (N/m).
    pub linear_stiffness: f64,
    /// 1.99 pR (N/m).
    pub wrinkled_stiffness: f64,
    /// δ_c (m), Δ_c and f(δ_c) (N) of the onset of wrinkling used, and how it was decided.
    pub onset_depth: f64,
    pub onset_delta: f64,
    pub onset_force: f64,
    pub onset_criterion: String,
    pub warnings: Vec<String>,
}

/// The force curve of `shell` at the depths δ (m), by [`force_curve`] (its regimes,
/// stitching and warnings), in increasing depth, returned in the caller's order.
pub fn curve(depths: &[f64], shell: Shell) -> Result<Curve, Failure> {
    let scales = Scales::new(shell)?;
    if let Some(d) = depths.iter().find(|d| !(d.is_finite() && **d > 0.0)) {
        return Err(Failure::BadInput(format!(
            "the indentation depth δ = {d} m is outside the accepted range (0, ∞)"
        )));
    }
    let order = increasing(depths);
    let sorted: Vec<f64> = order.iter().map(|&i| depths[i]).collect();
    let c = force_curve(&scales, &sorted, |_| {})?;
    let points: Vec<CurvePoint> = c
        .points
        .iter()
        .zip(&sorted)
        .map(|(p, &depth)| CurvePoint {
            depth,
            delta: p.delta,
            force: scales.force_to_si(p.force),
            regime: p.label(),
            l_inner: p.l_inner.map(|v| scales.radius_to_si(v)),
            l_outer: p.l_outer.map(|v| scales.radius_to_si(v)),
            wrinkle_number: p.wrinkle_number,
        })
        .collect();
    Ok(Curve {
        points: unsort(&order, points)?,
        scales,
        linear_stiffness: scales.stiffness_to_si(c.linear_stiffness),
        wrinkled_stiffness: scales.stiffness_to_si(c.wrinkled_stiffness),
        onset_depth: scales.depth_to_si(c.onset.delta_c),
        onset_delta: c.onset.delta_c,
        onset_force: scales.force_to_si(c.onset.force_c),
        onset_criterion: format!("{:?}", c.onset.criterion),
        warnings: c.warnings,
    })
}
