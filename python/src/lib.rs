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

use adapter::{Axisym, Profiles, Stats};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

pub use errors::ConvergenceError;

/// The depths of a call as a vector (the GIL is released only after this copy).
fn depths(delta: &PyReadonlyArray1<'_, f64>) -> PyResult<Vec<f64>> {
    Ok(delta.as_slice()?.to_vec())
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
        .detach(|| adapter::axisym(&deltas, tau, nu))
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
        .detach(|| adapter::onset(tau, nu))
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
        .detach(|| adapter::tension_field(&deltas, nu))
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
        .detach(|| adapter::wrinkles(&deltas, tau, nu))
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

/// The constants of the large-indentation limit.
#[pyfunction]
fn constants(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let c = py.detach(adapter::constants);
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
            std::hint::black_box(adapter::tension_field_force(std::hint::black_box(delta))?);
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
    m.add_function(wrap_pyfunction!(constants, m)?)?;
    m.add_function(wrap_pyfunction!(_time_tension_field, m)?)?;
    m.add_function(wrap_pyfunction!(_spin_holding_gil, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
