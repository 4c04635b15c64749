//! `shellindent.Scales`: the library's `Scales`, the one owner of every conversion between SI
//! units and the dimensionless variables of the SI (eq. ndim:p>0). Each conversion takes a
//! number or an array-like and returns the same kind.

use numpy::{PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use shellindent_theory::{Scales, Shell};

/// A thin spherical shell under pressure, in SI units, and its scales.
#[pyclass(name = "Scales", module = "shellindent", frozen)]
pub struct PyScales(Scales);

/// Apply `f` to a number (a float back) or to every element of an array-like (an array of
/// the same shape back).
fn map<'py>(x: &Bound<'py, PyAny>, f: impl Fn(f64) -> f64) -> PyResult<Bound<'py, PyAny>> {
    let py = x.py();
    if let Ok(v) = x.extract::<f64>() {
        return Ok(f(v).into_pyobject(py)?.into_any());
    }
    let np = py.import("numpy")?;
    let arr = np.getattr("asarray")?.call1((x, "float64"))?;
    let arr: PyReadonlyArrayDyn<'py, f64> = arr.extract()?;
    let out = arr.as_array().mapv(f);
    Ok(PyArrayDyn::from_owned_array(py, out).into_any())
}

#[pymethods]
impl PyScales {
    /// The paper's aluminium sphere by default (τ ≈ 52.5). E in Pa, t and R in m, p in Pa.
    #[new]
    #[pyo3(signature = (*, young = 70e9, thickness = 0.3e-3, radius = 1.0, poisson = 0.3, pressure = 0.1e6))]
    fn new(young: f64, thickness: f64, radius: f64, poisson: f64, pressure: f64) -> PyResult<Self> {
        Scales::new(Shell {
            young,
            thickness,
            radius,
            poisson,
            pressure,
        })
        .map(PyScales)
        .map_err(|e| PyValueError::new_err(e.to_string()))
    }
    /// Young's modulus E (Pa).
    #[getter]
    fn young(&self) -> f64 {
        self.0.shell.young
    }
    /// Thickness t (m).
    #[getter]
    fn thickness(&self) -> f64 {
        self.0.shell.thickness
    }
    /// Radius R (m).
    #[getter]
    fn radius(&self) -> f64 {
        self.0.shell.radius
    }
    /// Poisson's ratio ν.
    #[getter]
    fn poisson(&self) -> f64 {
        self.0.shell.poisson
    }
    /// Internal pressure p (Pa).
    #[getter]
    fn pressure(&self) -> f64 {
        self.0.shell.pressure
    }
    /// Stretching stiffness Y = Et (N/m).
    #[getter]
    fn stretching(&self) -> f64 {
        self.0.stretching
    }
    /// Bending stiffness B = Et³/[12(1 − ν²)] (N m).
    #[getter]
    fn bending(&self) -> f64 {
        self.0.bending
    }
    /// The pressure length ℓ_p = (pR³/Et)^{1/2} (m).
    #[getter]
    fn l_p(&self) -> f64 {
        self.0.l_p
    }
    /// The dimensionless pressure τ = pR²/(Et·B)^{1/2}.
    #[getter]
    fn tau(&self) -> f64 {
        self.0.tau
    }
    /// Δ = δR/ℓ_p² from a depth δ (m).
    fn depth_to_dimensionless<'py>(
        &self,
        delta: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        map(delta, |v| self.0.depth_to_dimensionless(v))
    }
    /// δ (m) from Δ.
    fn depth_to_si<'py>(&self, delta: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        map(delta, |v| self.0.depth_to_si(v))
    }
    /// ρ = r/ℓ_p from a radius r (m).
    fn radius_to_dimensionless<'py>(&self, r: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        map(r, |v| self.0.radius_to_dimensionless(v))
    }
    /// r (m) from ρ.
    fn radius_to_si<'py>(&self, rho: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        map(rho, |v| self.0.radius_to_si(v))
    }
    /// ζ (m) from Z = Rζ/ℓ_p².
    fn deflection_to_si<'py>(&self, z: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        map(z, |v| self.0.deflection_to_si(v))
    }
    /// f (N) from F = f/(pℓ_p²).
    fn force_to_si<'py>(&self, force: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        map(force, |v| self.0.force_to_si(v))
    }
    /// F from a force f (N).
    fn force_to_dimensionless<'py>(&self, f: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        map(f, |v| self.0.force_to_dimensionless(v))
    }
    /// A stress resultant (N/m) from its value in units of pR.
    fn stress_to_si<'py>(&self, sigma: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        map(sigma, |v| self.0.stress_to_si(v))
    }
    /// The Airy potential ψ (N) from Ψ = ψ/(pRℓ_p).
    fn airy_to_si<'py>(&self, psi: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        map(psi, |v| self.0.airy_to_si(v))
    }
    /// A stiffness f/δ (N/m) from k = F/Δ (units of pR).
    fn stiffness_to_si<'py>(&self, k: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        map(k, |v| self.0.stiffness_to_si(v))
    }
    /// u_r (m) from U_r = u_r Y/(pRℓ_p).
    fn displacement_to_si<'py>(&self, u: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        map(u, |v| self.0.displacement_to_si(v))
    }
    /// An energy (J) from its value in units of pℓ_p⁴/R.
    fn energy_to_si<'py>(&self, e: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        map(e, |v| self.0.energy_to_si(v))
    }
    fn __repr__(&self) -> String {
        let s = &self.0.shell;
        format!(
            "Scales(young={:?}, thickness={:?}, radius={:?}, poisson={:?}, pressure={:?})  # l_p = {:.6e} m, tau = {:.6}",
            s.young, s.thickness, s.radius, s.poisson, s.pressure, self.0.l_p, self.0.tau
        )
    }
}
