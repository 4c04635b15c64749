"""Type stub of the compiled module ``shellindent._native`` (pyo3). Use the functions of
``shellindent`` itself: they take numbers or array-likes and return dataclasses; these take
1-D float64 arrays and return dicts of columns."""

from typing import Any, Callable, Dict, List, Optional, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = Union[float, npt.ArrayLike]

class ConvergenceError(RuntimeError):
    """A solver did not converge."""

    stats: Optional[Dict[str, Any]]
    """status, nodes, newton_iterations, rounds, factorizations, max_rms_residual,
    max_bc_residual of the failed solve, or None where it failed before a solve."""
    delta: Optional[float]
    """The depth Δ of a sweep that failed there, or None."""

class Scales:
    """A thin spherical shell under pressure, in SI units, and its scales (SI eq. ndim:p>0).

    Defaults: the paper's aluminium sphere (E = 70 GPa, t = 0.3 mm, R = 1 m, ν = 0.3,
    p = 0.1 MPa; τ ≈ 52.5). A non-physical shell is a ValueError naming the value.
    Each conversion takes a number (returns a float) or an array-like (returns an array of
    the same shape)."""

    def __init__(
        self,
        *,
        young: float = 70e9,
        thickness: float = 0.3e-3,
        radius: float = 1.0,
        poisson: float = 0.3,
        pressure: float = 0.1e6,
    ) -> None: ...
    @property
    def young(self) -> float:
        """Young's modulus E (Pa)."""
    @property
    def thickness(self) -> float:
        """Thickness t (m)."""
    @property
    def radius(self) -> float:
        """Radius R (m)."""
    @property
    def poisson(self) -> float:
        """Poisson's ratio ν."""
    @property
    def pressure(self) -> float:
        """Internal pressure p (Pa)."""
    @property
    def stretching(self) -> float:
        """Stretching stiffness Y = Et (N/m)."""
    @property
    def bending(self) -> float:
        """Bending stiffness B = Et³/[12(1 − ν²)] (N m)."""
    @property
    def l_p(self) -> float:
        """The pressure length ℓ_p = (pR³/Et)^{1/2} (m)."""
    @property
    def tau(self) -> float:
        """The dimensionless pressure τ = pR²/(Et·B)^{1/2}."""
    def depth_to_dimensionless(self, delta: ArrayLike) -> Any:
        """Δ = δR/ℓ_p² from a depth δ (m)."""
    def depth_to_si(self, delta: ArrayLike) -> Any:
        """δ (m) from Δ."""
    def radius_to_dimensionless(self, r: ArrayLike) -> Any:
        """ρ = r/ℓ_p from a radius r (m)."""
    def radius_to_si(self, rho: ArrayLike) -> Any:
        """r (m) from ρ."""
    def deflection_to_si(self, z: ArrayLike) -> Any:
        """ζ (m) from Z = Rζ/ℓ_p²."""
    def force_to_si(self, force: ArrayLike) -> Any:
        """f (N) from F = f/(pℓ_p²)."""
    def force_to_dimensionless(self, f: ArrayLike) -> Any:
        """F from a force f (N)."""
    def stress_to_si(self, sigma: ArrayLike) -> Any:
        """A stress resultant (N/m) from its value in units of pR."""
    def airy_to_si(self, psi: ArrayLike) -> Any:
        """ψ (N) from Ψ = ψ/(pRℓ_p)."""
    def stiffness_to_si(self, k: ArrayLike) -> Any:
        """f/δ (N/m) from k = F/Δ (units of pR)."""
    def displacement_to_si(self, u: ArrayLike) -> Any:
        """u_r (m) from U_r = u_r Y/(pRℓ_p)."""
    def energy_to_si(self, e: ArrayLike) -> Any:
        """An energy (J) from its value in units of pℓ_p⁴/R."""

Columns = Dict[str, Any]

def axisym(delta: npt.NDArray[np.float64], tau: Optional[float], nu: float) -> Columns: ...
def onset(tau: Optional[float], nu: float) -> Dict[str, float]: ...
def tension_field(delta: npt.NDArray[np.float64], nu: float) -> Columns: ...
def wrinkles(delta: npt.NDArray[np.float64], tau: float, nu: float) -> Columns: ...
def curve(
    depth: npt.NDArray[np.float64],
    young: float,
    thickness: float,
    radius: float,
    poisson: float,
    pressure: float,
) -> Columns: ...
def stability(tau: npt.NDArray[np.float64]) -> Columns:
    """The linear-stability onset at each τ in (4, 1e6]: tau, delta_c, m_c, m_c_continuous,
    delta_c_continuous, hoop_onset, dense_solves, neutral_m and neutral_delta (one array per
    τ)."""
def fit(
    depth: npt.NDArray[np.float64],
    force: npt.NDArray[np.float64],
    sigma: Optional[npt.NDArray[np.float64]],
    radius: float,
    poisson: float,
    thickness: Optional[float],
    unknowns: List[str],
    pressure: Optional[float],
    stretching: Optional[float],
    young: Optional[float],
    offset: float,
    join: str,
    onset_delta: Optional[float],
    cache_dir: Optional[str],
    cache: bool,
) -> Columns:
    """The fit of a measured curve (m, N): pressure, stretching, young, offset, tau, l_p,
    estimates (dicts with name, unit, value, standard_error, covariance_interval,
    profile_interval), chi2, dof, reduced_chi2, residual_scatter, sigma_given, correlation,
    the per-point columns depth, force, model, residual, normalized_residual, delta, regime,
    and iterations, evaluations, interpolation_error, onset_depth, warnings."""
def simulate(
    config: str,
    source: Optional[str],
    out: Optional[str],
    progress: Optional[Callable[[int, int, float, float], Any]],
) -> Columns:
    """The thin-shell simulation of a TOML (``source`` names it) or JSON (``source`` None)
    configuration; per-step columns (F(δ), energies, the rows of wrinkles.csv), onset,
    newton, nodes, dofs, config (JSON text), written."""
def constants() -> Dict[str, Union[float, List[float]]]: ...
def _time_tension_field(delta: float, repeats: int) -> float:
    """Seconds per cold tension-field solve at Δ, timed in Rust (benchmark peer)."""
def _spin_holding_gil(seconds: float) -> int:
    """Busy-wait holding the GIL (control of the GIL test)."""
