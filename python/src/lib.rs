//! `shellindent._native`: the compiled half of the Python package `shellindent`.
//!
//! Conversions only: numpy arrays in, [`adapter`] called with the GIL released
//! (`Python::detach`), its plain structs out as dicts of numpy arrays and numbers, which the
//! pure-Python half (`shellindent/__init__.py`) turns into dataclasses. Errors: bad input is
//! a `ValueError` and a solver that did not converge a [`ConvergenceError`] carrying the
//! solver statistics, each with the library's one-line message ([`errors`]).

mod adapter;
mod errors;
mod scales;

use adapter::fit::{Cache, Request as FitRequest};
use adapter::simulation::{Config, NewtonStats, Step};
use adapter::theory::{self, Axisym, Profiles};
use adapter::Stats;
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use shellindent_fit::estimator::Interval;
use shellindent_sim::tables::WrinkleRow;

pub use errors::ConvergenceError;

/// The depths of a call as a vector (the GIL is released only after this copy).
fn depths(delta: &PyReadonlyArray1<'_, f64>) -> PyResult<Vec<f64>> {
    Ok(delta.as_slice()?.to_vec())
}

/// An optional count as a number (None: NaN later).
fn as_f64(m: Option<usize>) -> Option<f64> {
    m.map(|v| v as f64)
}

fn array<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, v)
}

/// One column of numbers over the points of a sweep, as a numpy array.
fn column<'py, T>(py: Python<'py>, pts: &[T], f: impl Fn(&T) -> f64) -> Bound<'py, PyArray1<f64>> {
    array(py, pts.iter().map(f).collect())
}

pub(crate) fn stats_dict<'py>(py: Python<'py>, s: &Stats) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("status", &s.status)?;
    d.set_item("nodes", s.nodes)?;
    d.set_item("newton_iterations", s.newton_iterations)?;
    d.set_item("rounds", s.rounds)?;
    d.set_item("factorizations", s.factorizations)?;
    d.set_item("max_rms_residual", s.max_rms_residual)?;
    d.set_item("max_bc_residual", s.max_bc_residual)?;
    Ok(d)
}

pub(crate) fn newton_dict<'py>(py: Python<'py>, s: &NewtonStats) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("status", &s.status)?;
    d.set_item("iterations", s.iterations)?;
    d.set_item("residual", s.residual)?;
    d.set_item("shifts", s.shifts)?;
    d.set_item("factorizations", s.factorizations)?;
    d.set_item("stable", s.stable)?;
    d.set_item("step", s.step)?;
    d.set_item("depth", s.depth)?;
    Ok(d)
}

fn profiles_dict<'py>(py: Python<'py>, p: Profiles) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("rho", array(py, p.rho))?;
    d.set_item("z", array(py, p.z))?;
    d.set_item("slope", array(py, p.slope))?;
    d.set_item("psi", array(py, p.psi))?;
    d.set_item("sigma_rr", array(py, p.sigma_rr))?;
    d.set_item("sigma_tt", array(py, p.sigma_tt))?;
    d.set_item("u_r", array(py, p.u_r))?;
    Ok(d)
}

/// The per-point profiles and solver statistics of a sweep, as two lists.
fn per_point<'py>(
    py: Python<'py>,
    d: &Bound<'py, PyDict>,
    items: Vec<(Profiles, Stats)>,
) -> PyResult<()> {
    let profiles = PyList::empty(py);
    let stats = PyList::empty(py);
    for (p, s) in items {
        profiles.append(profiles_dict(py, p)?)?;
        stats.append(stats_dict(py, &s)?)?;
    }
    d.set_item("profiles", profiles)?;
    d.set_item("stats", stats)?;
    Ok(())
}

/// The axisymmetric shell at each depth Δ (membrane when `tau` is None); a dict of columns.
#[pyfunction]
#[pyo3(signature = (delta, tau, nu))]
fn axisym<'py>(
    py: Python<'py>,
    delta: PyReadonlyArray1<'py, f64>,
    tau: Option<f64>,
    nu: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let deltas = depths(&delta)?;
    let pts: Vec<Axisym> = py
        .detach(|| theory::axisym(&deltas, tau, nu))
        .map_err(|e| errors::to_py(py, e))?;
    let d = PyDict::new(py);
    d.set_item("delta", column(py, &pts, |p| p.delta))?;
    d.set_item("force", column(py, &pts, |p| p.force))?;
    d.set_item("hoop_min", column(py, &pts, |p| p.hoop_min))?;
    d.set_item("rho_hoop_min", column(py, &pts, |p| p.rho_hoop_min))?;
    let zone = |p: &Axisym, i: usize| {
        p.compressive_zone
            .map(|z| if i == 0 { z.0 } else { z.1 })
            .unwrap_or(f64::NAN)
    };
    d.set_item("zone_inner", column(py, &pts, |p| zone(p, 0)))?;
    d.set_item("zone_outer", column(py, &pts, |p| zone(p, 1)))?;
    per_point(
        py,
        &d,
        pts.into_iter().map(|p| (p.profiles, p.stats)).collect(),
    )?;
    Ok(d)
}

/// The onset of hoop compression (membrane when `tau` is None).
#[pyfunction]
#[pyo3(signature = (tau, nu))]
fn onset<'py>(py: Python<'py>, tau: Option<f64>, nu: f64) -> PyResult<Bound<'py, PyDict>> {
    let o = py
        .detach(|| theory::onset(tau, nu))
        .map_err(|e| errors::to_py(py, e))?;
    let d = PyDict::new(py);
    d.set_item("delta_c", o.delta_c)?;
    d.set_item("rho_c", o.rho_c)?;
    d.set_item("force_c", o.force_c)?;
    Ok(d)
}

/// The wrinkled shell (tension-field theory) at each depth Δ.
#[pyfunction]
#[pyo3(signature = (delta, nu))]
fn tension_field<'py>(
    py: Python<'py>,
    delta: PyReadonlyArray1<'py, f64>,
    nu: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let deltas = depths(&delta)?;
    let pts = py
        .detach(|| theory::tension_field(&deltas, nu))
        .map_err(|e| errors::to_py(py, e))?;
    let d = PyDict::new(py);
    d.set_item("delta", column(py, &pts, |p| p.delta))?;
    d.set_item("force", column(py, &pts, |p| p.force))?;
    d.set_item("c", column(py, &pts, |p| p.c))?;
    d.set_item("l_inner", column(py, &pts, |p| p.l_inner))?;
    d.set_item("l_outer", column(py, &pts, |p| p.l_outer))?;
    per_point(
        py,
        &d,
        pts.into_iter().map(|p| (p.profiles, p.stats)).collect(),
    )?;
    Ok(d)
}

/// Energies of the wrinkled shell and the wrinkle number at each depth Δ.
#[pyfunction]
#[pyo3(signature = (delta, tau, nu))]
fn wrinkles<'py>(
    py: Python<'py>,
    delta: PyReadonlyArray1<'py, f64>,
    tau: f64,
    nu: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let deltas = depths(&delta)?;
    let pts = py
        .detach(|| theory::wrinkles(&deltas, tau, nu))
        .map_err(|e| errors::to_py(py, e))?;
    let d = PyDict::new(py);
    d.set_item("delta", column(py, &pts, |p| p.delta))?;
    d.set_item("force", column(py, &pts, |p| p.force))?;
    d.set_item("l_inner", column(py, &pts, |p| p.l_inner))?;
    d.set_item("l_outer", column(py, &pts, |p| p.l_outer))?;
    d.set_item("gas_work", column(py, &pts, |p| p.gas_work))?;
    d.set_item(
        "gas_work_over_delta2",
        column(py, &pts, |p| p.gas_work_over_delta2),
    )?;
    d.set_item("strain", column(py, &pts, |p| p.strain))?;
    d.set_item("strain_annulus", column(py, &pts, |p| p.strain_annulus))?;
    d.set_item("stretch_wrinkles", column(py, &pts, |p| p.stretch_wrinkles))?;
    d.set_item("bend_wrinkles", column(py, &pts, |p| p.bend_wrinkles))?;
    d.set_item("wrinkle_number", column(py, &pts, |p| p.wrinkle_number))?;
    d.set_item(
        "scaling_prefactor",
        column(py, &pts, |p| p.scaling_prefactor),
    )?;
    Ok(d)
}

/// The force curve of a physical shell at depths δ (m), in SI units.
#[pyfunction]
#[pyo3(signature = (depth, young, thickness, radius, poisson, pressure))]
fn curve<'py>(
    py: Python<'py>,
    depth: PyReadonlyArray1<'py, f64>,
    young: f64,
    thickness: f64,
    radius: f64,
    poisson: f64,
    pressure: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let depths = depths(&depth)?;
    let shell = shellindent_theory::Shell {
        young,
        thickness,
        radius,
        poisson,
        pressure,
    };
    let c = py
        .detach(|| theory::curve(&depths, shell))
        .map_err(|e| errors::to_py(py, e))?;
    let pts = &c.points;
    let or_nan = |v: Option<f64>| v.unwrap_or(f64::NAN);
    let d = PyDict::new(py);
    d.set_item("depth", column(py, pts, |p| p.depth))?;
    d.set_item("delta", column(py, pts, |p| p.delta))?;
    d.set_item("force", column(py, pts, |p| p.force))?;
    d.set_item("regime", pts.iter().map(|p| p.regime).collect::<Vec<_>>())?;
    d.set_item("l_inner", column(py, pts, |p| or_nan(p.l_inner)))?;
    d.set_item("l_outer", column(py, pts, |p| or_nan(p.l_outer)))?;
    d.set_item(
        "wrinkle_number",
        column(py, pts, |p| or_nan(p.wrinkle_number)),
    )?;
    d.set_item("l_p", c.scales.l_p)?;
    d.set_item("tau", c.scales.tau)?;
    d.set_item("linear_stiffness", c.linear_stiffness)?;
    d.set_item("wrinkled_stiffness", c.wrinkled_stiffness)?;
    d.set_item("onset_depth", c.onset_depth)?;
    d.set_item("onset_delta", c.onset_delta)?;
    d.set_item("onset_force", c.onset_force)?;
    d.set_item("onset_criterion", &c.onset_criterion)?;
    d.set_item("warnings", &c.warnings)?;
    Ok(d)
}

/// The thin-shell simulation of a configuration: TOML text (`source` names it in messages)
/// or, with `source` None, JSON. `out`: a folder for the program's files, or None.
/// `progress`: None, or a callable `progress(step, steps, depth_m, force_n)` called (with the
/// GIL) after each converged load step.
#[pyfunction]
#[pyo3(signature = (config, source, out, progress))]
fn simulate<'py>(
    py: Python<'py>,
    config: String,
    source: Option<String>,
    out: Option<std::path::PathBuf>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let config = match source {
        Some(source) => Config::Toml {
            text: config,
            source,
        },
        None => Config::Json(config),
    };
    let mut callback_error: Option<PyErr> = None;
    let result = py.detach(|| {
        let mut report = |step: usize, total: usize, depth: f64, force: f64| {
            let Some(cb) = &progress else { return };
            if callback_error.is_some() {
                return;
            }
            Python::attach(|py| {
                if let Err(e) = cb.call1(py, (step, total, depth, force)) {
                    callback_error = Some(e);
                }
            });
        };
        adapter::simulation::simulate(config, out.as_deref(), &mut report)
    });
    if let Some(e) = callback_error {
        return Err(e);
    }
    let sim = result.map_err(|e| errors::to_py(py, e))?;
    let steps: &[Step] = &sim.steps;
    let d = PyDict::new(py);
    d.set_item("step", steps.iter().map(|s| s.step).collect::<Vec<_>>())?;
    d.set_item("depth", column(py, steps, |s| s.depth))?;
    d.set_item("force", column(py, steps, |s| s.force))?;
    d.set_item("membrane_energy", column(py, steps, |s| s.membrane_energy))?;
    d.set_item("bending_energy", column(py, steps, |s| s.bending_energy))?;
    d.set_item("volume", column(py, steps, |s| s.volume))?;
    d.set_item("solves", steps.iter().map(|s| s.solves).collect::<Vec<_>>())?;
    // The wrinkle measurements, the rows of wrinkles.csv: NaN where there is none (a step
    // without measurements, no pressure for the dimensionless ones, no zone, the envelope's
    // zone before the onset).
    let nan = f64::NAN;
    let rows: Vec<Option<&WrinkleRow>> = steps
        .iter()
        .map(|s| sim.wrinkles.iter().find(|r| r.step == s.step))
        .collect();
    type Measure = dyn Fn(&WrinkleRow) -> Option<f64>;
    let cols: [(&str, &Measure); 14] = [
        ("delta", &|r| r.delta),
        ("force_dimensionless", &|r| r.force_dimensionless),
        ("wrinkle_number", &|r| as_f64(r.m)),
        ("wrinkle_number_fraction", &|r| Some(r.m_fraction)),
        ("amplitude", &|r| Some(r.amplitude)),
        ("amplitude_over_thickness", &|r| {
            Some(r.amplitude_over_thickness)
        }),
        ("amplitude_radius", &|r| Some(r.amplitude_radius)),
        ("l_inner_envelope", &|r| r.zone_envelope.map(|z| z.0)),
        ("l_outer_envelope", &|r| r.zone_envelope.map(|z| z.1)),
        ("l_inner_hoop", &|r| r.zone_hoop.map(|z| z.0)),
        ("l_outer_hoop", &|r| r.zone_hoop.map(|z| z.1)),
        ("gas_work", &|r| Some(r.gas)),
        ("lowest_eigenvalue", &|r| r.lowest_eigenvalue),
        ("lowest_mode_m", &|r| as_f64(r.lowest_mode_m)),
    ];
    for (name, f) in cols {
        let v: Vec<f64> = rows.iter().map(|r| r.and_then(f).unwrap_or(nan)).collect();
        d.set_item(name, array(py, v))?;
    }
    let flag =
        |f: fn(&WrinkleRow) -> bool| rows.iter().map(|r| r.is_some_and(f)).collect::<Vec<_>>();
    d.set_item("stable", flag(|r| r.stable))?;
    d.set_item("switched", flag(|r| r.switched))?;
    match &sim.onset {
        Some(o) => {
            let od = PyDict::new(py);
            od.set_item("depth", o.depth)?;
            od.set_item("m", o.m)?;
            od.set_item("method", &o.method)?;
            od.set_item("switched", o.switched)?;
            od.set_item("stable_depth", o.stable_depth)?;
            od.set_item("beyond_depth", o.beyond_depth)?;
            d.set_item("onset", od)?;
        }
        None => d.set_item("onset", py.None())?,
    }
    let newton = PyList::empty(py);
    for s in steps {
        newton.append(newton_dict(py, &s.newton)?)?;
    }
    d.set_item("newton", newton)?;
    d.set_item("nodes", sim.nodes)?;
    d.set_item("dofs", sim.dofs)?;
    d.set_item("config", &sim.config)?;
    d.set_item(
        "written",
        sim.written
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>(),
    )?;
    Ok(d)
}

/// The linear-stability onset of wrinkling at each τ (a dict of columns; `neutral_m`,
/// `neutral_delta`: one array per τ).
#[pyfunction]
#[pyo3(signature = (tau))]
fn stability<'py>(
    py: Python<'py>,
    tau: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let taus = depths(&tau)?;
    let pts = py
        .detach(|| adapter::stability::stability(&taus))
        .map_err(|e| errors::to_py(py, e))?;
    let d = PyDict::new(py);
    d.set_item("tau", column(py, &pts, |p| p.tau))?;
    d.set_item("delta_c", column(py, &pts, |p| p.delta_c))?;
    d.set_item("m_c", pts.iter().map(|p| p.m_c).collect::<Vec<_>>())?;
    d.set_item("m_c_continuous", column(py, &pts, |p| p.m_c_continuous))?;
    d.set_item(
        "delta_c_continuous",
        column(py, &pts, |p| p.delta_c_continuous),
    )?;
    d.set_item("hoop_onset", column(py, &pts, |p| p.hoop_onset))?;
    d.set_item(
        "dense_solves",
        pts.iter().map(|p| p.dense_solves).collect::<Vec<_>>(),
    )?;
    let ms = PyList::empty(py);
    let ds = PyList::empty(py);
    for p in &pts {
        ms.append(column(py, &p.neutral, |n| n.0))?;
        ds.append(column(py, &p.neutral, |n| n.1))?;
    }
    d.set_item("neutral_m", ms)?;
    d.set_item("neutral_delta", ds)?;
    Ok(d)
}

fn interval<'py>(py: Python<'py>, i: &Interval) -> PyResult<Bound<'py, PyAny>> {
    Ok((i.lo, i.hi).into_pyobject(py)?.into_any())
}

/// Fit a measured curve (SI units); the result as a dict (estimates, intervals, per-point
/// columns).
#[pyfunction]
#[pyo3(signature = (depth, force, sigma, radius, poisson, thickness, unknowns, pressure,
                    stretching, young, offset, join, onset_delta, cache_dir, cache))]
#[allow(clippy::too_many_arguments)]
fn fit<'py>(
    py: Python<'py>,
    depth: PyReadonlyArray1<'py, f64>,
    force: PyReadonlyArray1<'py, f64>,
    sigma: Option<PyReadonlyArray1<'py, f64>>,
    radius: f64,
    poisson: f64,
    thickness: Option<f64>,
    unknowns: Vec<String>,
    pressure: Option<f64>,
    stretching: Option<f64>,
    young: Option<f64>,
    offset: f64,
    join: String,
    onset_delta: Option<f64>,
    cache_dir: Option<std::path::PathBuf>,
    cache: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let request = FitRequest {
        depth: depths(&depth)?,
        force: depths(&force)?,
        sigma: sigma.as_ref().map(depths).transpose()?,
        radius,
        poisson,
        thickness,
        unknowns,
        pressure,
        stretching,
        young,
        offset,
        join,
        onset_delta,
        cache: match (cache, cache_dir) {
            (false, _) => Cache::Memory,
            (true, Some(d)) => Cache::Dir(d),
            (true, None) => Cache::Default,
        },
    };
    let f = py
        .detach(|| adapter::fit::fit(&request))
        .map_err(|e| errors::to_py(py, e))?;
    let d = PyDict::new(py);
    d.set_item("pressure", f.pressure)?;
    d.set_item("stretching", f.stretching)?;
    d.set_item("young", f.young)?;
    d.set_item("offset", f.offset)?;
    d.set_item("tau", f.tau)?;
    d.set_item("l_p", f.l_p)?;
    let estimates = PyList::empty(py);
    for e in &f.estimates {
        let ed = PyDict::new(py);
        ed.set_item("name", e.name)?;
        ed.set_item("unit", e.unit)?;
        ed.set_item("value", e.value)?;
        ed.set_item("standard_error", e.standard_error)?;
        ed.set_item("covariance_interval", interval(py, &e.covariance_interval)?)?;
        match &e.profile_interval {
            Some(i) => ed.set_item("profile_interval", interval(py, i)?)?,
            None => ed.set_item("profile_interval", py.None())?,
        }
        estimates.append(ed)?;
    }
    d.set_item("estimates", estimates)?;
    d.set_item("chi2", f.chi2)?;
    d.set_item("dof", f.dof)?;
    d.set_item("reduced_chi2", f.reduced_chi2)?;
    d.set_item("residual_scatter", f.residual_scatter)?;
    d.set_item("sigma_given", f.sigma_given)?;
    d.set_item("correlation", f.correlation.clone())?;
    let pts = &f.points;
    d.set_item("depth", column(py, pts, |p| p.depth))?;
    d.set_item("force", column(py, pts, |p| p.force))?;
    d.set_item("model", column(py, pts, |p| p.model))?;
    d.set_item("residual", column(py, pts, |p| p.residual))?;
    d.set_item(
        "normalized_residual",
        column(py, pts, |p| p.normalized_residual),
    )?;
    d.set_item("delta", column(py, pts, |p| p.delta))?;
    d.set_item("regime", pts.iter().map(|p| p.regime).collect::<Vec<_>>())?;
    d.set_item("iterations", f.iterations)?;
    d.set_item("evaluations", f.evaluations)?;
    d.set_item("interpolation_error", f.interpolation_error)?;
    d.set_item("onset_depth", f.onset_depth)?;
    d.set_item("warnings", &f.warnings)?;
    Ok(d)
}

/// The constants of the large-indentation limit.
#[pyfunction]
fn constants(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let c = py.detach(theory::constants);
    let d = PyDict::new(py);
    d.set_item("lambda_outer", c.lambda_outer)?;
    d.set_item("mu", c.mu)?;
    d.set_item("stiffness", c.stiffness)?;
    d.set_item("core_a", c.core_a)?;
    d.set_item("core_f", c.core_f)?;
    d.set_item("lambda_inner", c.lambda_inner)?;
    d.set_item("shape_sqrt", c.shape_sqrt.to_vec())?;
    d.set_item("shape_outer", c.shape_outer.to_vec())?;
    d.set_item("gas_work", c.gas_work)?;
    d.set_item("gas_work_mirror", c.gas_work_mirror)?;
    Ok(d)
}

/// Seconds per call of the tension-field solve at depth Δ from cold, timed in Rust over
/// `repeats` calls with the GIL released (the peer of the Python call in the overhead
/// benchmark `python/bench/overhead.py`).
#[pyfunction]
fn _time_tension_field(py: Python<'_>, delta: f64, repeats: usize) -> PyResult<f64> {
    let repeats = repeats.max(1);
    py.detach(|| {
        let t0 = std::time::Instant::now();
        for _ in 0..repeats {
            std::hint::black_box(theory::tension_field_force(std::hint::black_box(delta))?);
        }
        Ok(t0.elapsed().as_secs_f64() / repeats as f64)
    })
    .map_err(|e| errors::to_py(py, e))
}

/// A busy loop of about `seconds` that holds the GIL (the control of the GIL test: two
/// threads running it take twice as long as one).
#[pyfunction]
fn _spin_holding_gil(seconds: f64) -> u64 {
    let t0 = std::time::Instant::now();
    let mut n = 0u64;
    while t0.elapsed().as_secs_f64() < seconds {
        n = std::hint::black_box(n.wrapping_add(1));
    }
    n
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ConvergenceError", m.py().get_type::<ConvergenceError>())?;
    m.add_class::<scales::PyScales>()?;
    m.add_function(wrap_pyfunction!(axisym, m)?)?;
    m.add_function(wrap_pyfunction!(onset, m)?)?;
    m.add_function(wrap_pyfunction!(tension_field, m)?)?;
    m.add_function(wrap_pyfunction!(wrinkles, m)?)?;
    m.add_function(wrap_pyfunction!(curve, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(stability, m)?)?;
    m.add_function(wrap_pyfunction!(fit, m)?)?;
    m.add_function(wrap_pyfunction!(constants, m)?)?;
    m.add_function(wrap_pyfunction!(_time_tension_field, m)?)?;
    m.add_function(wrap_pyfunction!(_spin_holding_gil, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
