# Over 600 lines on purpose: the whole public API is this one module, mirroring the native
# module `_native` (and its stub `_native.pyi`) function for function, so that
# `help(shellindent)` and an editor show every call with its units in one place: the result
# classes first, then the calls, each a few lines of conversion.
"""shellindent: point indentation and wrinkling of thin pressurized elastic shells.

The theory of Vella, Ebrahimi, Vaziri & Davidovitch, *Wrinkling reveals a new isometry of
pressurized elastic shells* (EPL 2015), computed in Rust (``shellindent-theory``) and
called from numpy. Every solve runs with the GIL released.

Dimensionless quantities follow the paper's supplementary information (SI): with
Y = Et, B = Et³/[12(1−ν²)], ℓ_p = (pR³/Y)^{1/2} and τ = pR²/(YB)^{1/2},

==========================  =====================  ======
quantity                    dimensionless          SI
==========================  =====================  ======
depth                       Δ = δR/ℓ_p²            m
radius                      ρ = r/ℓ_p              m
deflection                  Z = Rζ/ℓ_p²            m
force                       F = f/(pℓ_p²)          N
stiffness                   k = F/Δ = f/(pRδ)      N/m
stress (force per length)   σ/(pR)                 N/m
Airy potential              Ψ = ψ/(pRℓ_p)          N
energy                      U/(pℓ_p⁴/R)            J
==========================  =====================  ======

:class:`Scales` converts between them. The functions that take depths accept a number
(and return numbers) or a 1-D array-like (and return arrays of the same length, solved by
one continuation in increasing depth, in the caller's order).

Errors: ``ValueError`` for bad input, :class:`ConvergenceError` (a ``RuntimeError``) when a
solver does not converge, with its statistics in ``.stats`` and the failing depth in
``.delta``; each carries the library's one-line message.
"""

from __future__ import annotations

import json as _json
import os as _os
import sys as _sys
import warnings as _warnings
from dataclasses import dataclass
from typing import Any, Callable, Dict, Optional, Tuple, Union

import numpy as np

from . import _native
from ._native import ConvergenceError, Scales

__version__ = _native.__version__

__all__ = [
    "Axisym",
    "Constants",
    "ConvergenceError",
    "Curve",
    "Estimate",
    "Fit",
    "Onset",
    "Profiles",
    "Scales",
    "Simulation",
    "SolverStats",
    "Stability",
    "TensionField",
    "ValidityWarning",
    "Wrinkles",
    "axisym",
    "constants",
    "curve",
    "fit",
    "onset",
    "simulate",
    "stability",
    "tension_field",
    "wrinkles",
]

FloatOrArray = Union[float, np.ndarray]


@dataclass(frozen=True)
class SolverStats:
    """Counters of the boundary-value solve that produced a solution."""

    status: str
    """``Converged``, ``TooManyNodes``, ``SingularJacobian`` or ``NoConvergence``."""
    nodes: int
    """Nodes of the final mesh."""
    newton_iterations: int
    """Newton iterations over all refinement rounds."""
    rounds: int
    """Rounds of mesh refinement."""
    factorizations: int
    """Factorizations of the collocation Jacobian."""
    max_rms_residual: float
    """Largest RMS relative residual over the intervals of the final mesh."""
    max_bc_residual: float
    """Largest absolute boundary residual."""


@dataclass(frozen=True)
class Profiles:
    """Profiles of one solution on its mesh (dimensionless, SI eq. ndim:p>0); equal lengths."""

    rho: np.ndarray
    """Radius ρ = r/ℓ_p."""
    z: np.ndarray
    """Deflection Z = Rζ/ℓ_p² (the mean shape in a wrinkled annulus)."""
    slope: np.ndarray
    """Z' = dZ/dρ."""
    psi: np.ndarray
    """Airy potential Ψ = ψ/(pRℓ_p)."""
    sigma_rr: np.ndarray
    """Radial stress σ_rr = Ψ/ρ, in units of pR."""
    sigma_tt: np.ndarray
    """Hoop stress σ_θθ = Ψ', in units of pR."""
    u_r: np.ndarray
    """Radial displacement U_r = u_r Y/(pRℓ_p) (SI eq. Utensile)."""


@dataclass(frozen=True)
class Axisym:
    """The axisymmetric (unwrinkled) shell at a depth or an array of depths.

    Scalar fields are floats for a scalar depth and arrays for an array of depths;
    ``profiles`` and ``stats`` are then tuples with one entry per depth.
    """

    delta: FloatOrArray
    """Depth Δ = δR/ℓ_p²."""
    tau: Optional[float]
    """Dimensionless pressure τ; ``None`` for the membrane model (τ = ∞)."""
    nu: float
    """Poisson's ratio ν (enters the radial displacement only)."""
    force: FloatOrArray
    """Force F = f/(pℓ_p²)."""
    stiffness: FloatOrArray
    """F/Δ = f/(pRδ)."""
    hoop_min: FloatOrArray
    """Minimum of the hoop stress σ_θθ (units of pR)."""
    rho_hoop_min: FloatOrArray
    """Where it is attained (ρ = r/ℓ_p)."""
    compressive_zone: Union[Optional[Tuple[float, float]], np.ndarray]
    """The annulus [ρ₁, ρ₂] where σ_θθ < 0: a pair or ``None`` for a scalar depth, an
    (n, 2) array with NaN rows where there is none for an array of depths."""
    profiles: Union[Profiles, Tuple[Profiles, ...]]
    stats: Union[SolverStats, Tuple[SolverStats, ...]]


@dataclass(frozen=True)
class Onset:
    """Where the hoop stress of the axisymmetric shell first vanishes."""

    delta_c: float
    """Onset depth Δ_c = δ_c R/ℓ_p² (membrane: 2.5196)."""
    rho_c: float
    """Where: ρ_c = r_c/ℓ_p (membrane: 0.5725)."""
    force_c: float
    """F(Δ_c) = f/(pℓ_p²)."""
    tau: Optional[float]
    """τ; ``None`` for the membrane model."""


@dataclass(frozen=True)
class Stability:
    """The onset of wrinkling by linear stability of the axisymmetric shell with bending
    (ours, beyond the paper, which quotes only m ~ τ^{1/2}): the depth at which a mode
    cos mθ first becomes neutral.

    Scalar fields are numbers for a scalar τ and arrays for an array of τ; ``neutral`` is
    then a tuple with one entry per τ.
    """

    tau: FloatOrArray
    """τ = pR²/(Et·B)^{1/2} (> 4)."""
    delta_c: FloatOrArray
    """Δ_c = min over integer m ≥ 2 of the neutral depth Δ_n(m; τ), Δ = δR/ℓ_p²."""
    m_c: Union[int, np.ndarray]
    """The wrinkle number at threshold: the integer minimizer m_c."""
    m_c_continuous: FloatOrArray
    """The minimizer over real m ≥ 2."""
    delta_c_continuous: FloatOrArray
    """Δ_n at ``m_c_continuous`` (≤ Δ_c)."""
    hoop_onset: FloatOrArray
    """Where the hoop stress of the same axisymmetric state first vanishes (Δ; the onset of
    :func:`onset`, below Δ_c: a wrinkle needs compression to pay for its bending)."""
    neutral: Union[Tuple[np.ndarray, np.ndarray], Tuple[Tuple[np.ndarray, np.ndarray], ...]]
    """The neutral points computed on the way, ``(m, delta_n)`` arrays sorted by m."""
    eigen_solves: Union[int, np.ndarray]
    """Eigenvalue solves of the banded collocation of the mode equations used."""
    base_solves: Union[int, np.ndarray]
    """Axisymmetric base-state solves used."""


@dataclass(frozen=True)
class TensionField:
    """The wrinkled shell in tension-field theory (τ = ∞): wrinkled annulus L_I < ρ < L_O."""

    delta: FloatOrArray
    """Depth Δ = δR/ℓ_p² (> Δ_c ≈ 2.52)."""
    force: FloatOrArray
    """Force F = f/(pℓ_p²)."""
    stiffness: FloatOrArray
    """F/Δ = f/(pRδ) (→ 1.990001 as Δ → ∞)."""
    c: FloatOrArray
    """C, with Ψ = C and σ_rr = C/ρ in the annulus (units of pRℓ_p)."""
    l_inner: FloatOrArray
    """Inner radius L_I of the wrinkled annulus (units of ℓ_p)."""
    l_outer: FloatOrArray
    """Outer radius L_O (units of ℓ_p)."""
    profiles: Union[Profiles, Tuple[Profiles, ...]]
    stats: Union[SolverStats, Tuple[SolverStats, ...]]


@dataclass(frozen=True)
class Wrinkles:
    """Energies of the wrinkled shell (units of pℓ_p⁴/R) and the wrinkle number."""

    delta: FloatOrArray
    tau: float
    nu: float
    force: FloatOrArray
    l_inner: FloatOrArray
    l_outer: FloatOrArray
    gas_work: FloatOrArray
    """Work of the gas U_gas."""
    gas_work_over_delta2: FloatOrArray
    """U_gas/Δ² (→ 0.995 as Δ → ∞)."""
    strain: FloatOrArray
    """Stretching energy of the tension field U_strain."""
    strain_annulus: FloatOrArray
    """Its part in the annulus, πC² ln(L_O/L_I)."""
    stretch_wrinkles: FloatOrArray
    """Stretching energy of the wrinkles at the optimum m*."""
    bend_wrinkles: FloatOrArray
    """Bending energy of the wrinkles at m*."""
    wrinkle_number: FloatOrArray
    """m* minimising U_s + U_b (main text eq. 18); not rounded."""
    scaling_prefactor: FloatOrArray
    """m*/[τ^{1/2}(Δ²/ln Δ)^{1/4}]."""


@dataclass(frozen=True)
class Constants:
    """The constants of the large-indentation limit (SI "Analytical results in the limit of
    large indentations"), each computed from its defining equation."""

    lambda_outer: float
    """λ_O: L_O = λ_O(δR)^{1/2}; [6(√5 − 2)]^{1/2} = 1.19013."""
    mu: float
    """μ: C = μpδ^{1/2}R^{3/2}; 0.328944."""
    stiffness: float
    """lim F/Δ = f/(pRδ); 1.990001."""
    core_a: float
    """The core constant A; −0.696529."""
    core_f: float
    """f = (1 + A)^{-1/2}; 1.81527."""
    lambda_inner: float
    """λ_I: L_I/ℓ_p = λ_I(ℓ_p²/δR)^{1/2}; 1.16923."""
    shape_sqrt: Tuple[float, float, float]
    """The universal shape ζ̄/δ: coefficients of x, x², x³ in x = r/(δR)^{1/2}."""
    shape_outer: Tuple[float, float, float]
    """The same in x = r/L_O."""
    gas_work: float
    """lim U_gas/(pRδ²); 0.995."""
    gas_work_mirror: float
    """Mirror buckling's U_gas/(pRδ²), π/2."""


class ValidityWarning(UserWarning):
    """The theory is used outside the range where it holds (τ not ≫ 1, Δ not ≪ exp(τ²),
    δ not ≪ R): the numbers are computed, but only indicative."""


@dataclass(frozen=True)
class Curve:
    """The force curve of a physical shell, in SI units, regime by regime.

    Per-depth fields are numbers for a scalar depth and arrays for an array of depths;
    fields defined only where the shell is wrinkled (``l_inner``, ``l_outer``,
    ``wrinkle_number``) are ``None`` (scalar) or NaN (array) elsewhere.
    """

    depth: FloatOrArray
    """Depth δ (m)."""
    delta: FloatOrArray
    """Δ = δR/ℓ_p²."""
    force: FloatOrArray
    """Force f (N)."""
    stiffness: FloatOrArray
    """f/δ (N/m)."""
    regime: Union[str, np.ndarray]
    """``linear`` (F within 1 % of the linear stiffness), ``axisymmetric`` (below the onset
    of wrinkling, the model with bending), ``wrinkled`` (tension-field theory), ``wrinkled
    (onset)`` (past the onset of the shell with bending, below the membrane's: solved with
    bending), ``isometry`` (wrinkled, F within 1 % of 1.99 pRδ)."""
    l_inner: Union[Optional[float], np.ndarray]
    """Inner radius of the wrinkled annulus (m)."""
    l_outer: Union[Optional[float], np.ndarray]
    """Outer radius of the wrinkled annulus (m)."""
    wrinkle_number: Union[Optional[float], np.ndarray]
    """The wrinkle number m* (main text eq. 18), not rounded."""
    scales: Scales
    """The shell and its scales (ℓ_p, τ)."""
    linear_stiffness: float
    """k(τ) pR, the stiffness as δ → 0 (N/m)."""
    wrinkled_stiffness: float
    """1.990001 pR, the stiffness of the wrinkly isometry as δ → ∞ (N/m)."""
    onset_depth: float
    """The depth δ_c of the onset of wrinkling used for the regimes (m)."""
    onset_delta: float
    """Its Δ_c."""
    onset_force: float
    """f(δ_c) (N)."""
    onset_criterion: str
    """How the onset was decided (``HoopStress``: where the hoop stress of the axisymmetric
    shell with bending first vanishes)."""
    warnings: Tuple[str, ...]
    """Where the theory is used outside its range (each also issued as a
    :class:`ValidityWarning`)."""


@dataclass(frozen=True)
class Estimate:
    """One fitted unknown, SI units, with its 95 % intervals."""

    name: str
    """``pressure``, ``stretching`` or ``offset``."""
    unit: str
    """``Pa``, ``N/m`` or ``m``."""
    value: float
    standard_error: float
    """From the covariance s²(JᵀJ)⁻¹ (s² = 1 with given uncertainties, else χ²/dof)."""
    covariance_interval: Tuple[float, float]
    """value ± q·(standard error) in the fitted variable (ln p, ln Et, δ₀): q = 1.96 with
    given uncertainties, else the Student-t quantile of the degrees of freedom."""
    profile_interval: Optional[Tuple[float, float]]
    """Where the profile χ² reaches χ²_min + q²s² (None: it does not close within a factor
    1000; a warning says so)."""


@dataclass(frozen=True)
class Fit:
    """The fit of a measured force–depth curve by the theory of the pressurized shell:
    f = pR(δ − δ₀)K(Δ; τ), Δ = (δ − δ₀)Et/(pR²), the tabulated model of ``shellindent fit``
    (linear and axisymmetric with bending below the onset of wrinkling, the membrane limit
    without a thickness, tension field above). SI units; per-point fields are arrays in the
    order of the data."""

    pressure: float
    """p (Pa): fitted, or the held value."""
    stretching: float
    """Et (N/m)."""
    young: Optional[float]
    """E = Et/t (Pa) with a known thickness, else None."""
    offset: float
    """Contact-point offset δ₀ (m)."""
    tau: Optional[float]
    """τ = pR²√(12(1−ν²))/(Et·t) with a thickness; None: the membrane limit."""
    l_p: float
    """ℓ_p = (pR³/Et)^{1/2} (m)."""
    estimates: Dict[str, Estimate]
    """The fitted unknowns by name (``pressure``, ``stretching``, ``offset``)."""
    chi2: float
    """Σ (residual/σ)² (σ: the uncertainties, or the largest force without them)."""
    dof: int
    """Points − unknowns."""
    reduced_chi2: float
    residual_scatter: float
    """s = [Σ residual²/dof]^{1/2} (N)."""
    sigma_given: bool
    correlation: np.ndarray
    """Correlation matrix of the fitted unknowns, in the order of ``estimates``."""
    depth: np.ndarray
    """Measured depth δ (m)."""
    force: np.ndarray
    """Measured force (N)."""
    model: np.ndarray
    """Model force at the estimates (N)."""
    residual: np.ndarray
    """force − model (N)."""
    normalized_residual: np.ndarray
    """Residual over its uncertainty (or over s)."""
    delta: np.ndarray
    """Δ of each point."""
    regime: np.ndarray
    """``linear``, ``axisymmetric``, ``wrinkled`` or ``isometry`` per point."""
    iterations: int
    """Levenberg–Marquardt iterations (the τ-free start, then the full model)."""
    evaluations: int
    interpolation_error: float
    """The model tables' interpolation error estimate (relative in f)."""
    onset_depth: float
    """The depth where the tension-field branch takes over (m, from the contact point)."""
    warnings: Tuple[str, ...]
    """Where the data leave the tabulated theory (each also a :class:`ValidityWarning`)."""


@dataclass(frozen=True)
class Simulation:
    """A thin-shell simulation (inflation, then the indentation steps), in SI units; one
    entry per converged load step, step 0 being the inflation."""

    step: np.ndarray
    """Load step index."""
    depth: np.ndarray
    """Indentation depth δ (m)."""
    force: np.ndarray
    """Indentation force f (N)."""
    membrane_energy: np.ndarray
    """Membrane (stretching) energy (J)."""
    bending_energy: np.ndarray
    """Bending energy (J)."""
    volume: np.ndarray
    """Enclosed volume (m³)."""
    delta: np.ndarray
    """Δ = δR/ℓ_p² (NaN without pressure)."""
    force_dimensionless: np.ndarray
    """F = f/(pℓ_p²)."""
    wrinkle_number: np.ndarray
    """Dominant azimuthal number m of the normal deflection (NaN: axisymmetric)."""
    wrinkle_number_fraction: np.ndarray
    """Fraction of the non-axisymmetric power in that m."""
    amplitude: np.ndarray
    """Largest azimuthal envelope A of the deflection (m)."""
    amplitude_over_thickness: np.ndarray
    """A/t."""
    amplitude_radius: np.ndarray
    """Its radius (m)."""
    l_inner_envelope: np.ndarray
    """Wrinkled zone L_I where the envelope exceeds 0.1 of its maximum (m; NaN where none,
    and before the onset of the run, where the envelope is the ring mesh's imprint on an
    axisymmetric state)."""
    l_outer_envelope: np.ndarray
    """L_O from the envelope (m)."""
    l_inner_hoop: np.ndarray
    """Compressive zone of the averaged hoop stress, L_I (m; NaN where none)."""
    l_outer_hoop: np.ndarray
    """L_O from the hoop stress (m)."""
    gas_work: np.ndarray
    """Gas work p(V_infl − V) (J)."""
    lowest_eigenvalue: np.ndarray
    """Lowest eigenvalue of the Hessian (Pa/m; NaN where it was not computed: without stability
    tracking, and at the states the tracking skips — far below the predicted onset and past
    it, unless ``stability.every_step`` — whose stability is then the ``stable`` column)."""
    lowest_mode_m: np.ndarray
    """Azimuthal number of its mode (NaN where the eigenvalue is)."""
    stable: np.ndarray
    """Whether the unshifted Hessian is positive definite at the state."""
    switched: np.ndarray
    """Whether the step was reached by branch switching along the lowest mode."""
    onset: Optional[Dict[str, Any]]
    """The onset of wrinkling along the path (depth δ_c in m, m, method, switched,
    stable_depth, beyond_depth), or None where the path did not cross it."""
    newton: Tuple[Dict[str, Any], ...]
    """Statistics of each step's last Newton solve (status, iterations, residual relative
    to the force scale, shifts, factorizations, stable)."""
    nodes: int
    """Nodes of the mesh."""
    dofs: int
    """Degrees of freedom."""
    config: Dict[str, Any]
    """The resolved configuration (every default filled in)."""
    written: Tuple[str, ...]
    """The files written into ``out`` (none without it)."""

    def wrinkles_table(self) -> Dict[str, np.ndarray]:
        """The per-step measurements as the columns of the program's ``wrinkles.csv`` in SI
        units (a dict of arrays: ``pandas.DataFrame(sim.wrinkles_table())``)."""
        names = ("step", "depth", "delta", "force", "force_dimensionless", "wrinkle_number",
                 "wrinkle_number_fraction", "amplitude", "amplitude_over_thickness",
                 "amplitude_radius", "l_inner_envelope", "l_outer_envelope", "l_inner_hoop",
                 "l_outer_hoop", "membrane_energy", "bending_energy", "gas_work",
                 "lowest_eigenvalue", "lowest_mode_m", "stable", "switched")
        return {n: getattr(self, n) for n in names}


def _depths(delta, name: str = "delta") -> Tuple[np.ndarray, bool]:
    """A number or a 1-D array-like as a contiguous float64 array, and whether it was a number."""
    try:
        a = np.asarray(delta, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{name} must be a number or a 1-D array of numbers: {e}") from None
    if a.ndim > 1:
        raise ValueError(f"{name} must be a number or a 1-D array of numbers, not of shape {a.shape}")
    return np.ascontiguousarray(a.reshape(-1)), a.ndim == 0


def _number(x, name: str) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {x!r} must be a number") from None


def _one(column: np.ndarray, scalar: bool) -> FloatOrArray:
    return float(column[0]) if scalar else column


def _per_point(raw: dict, scalar: bool):
    profiles = tuple(Profiles(**p) for p in raw["profiles"])
    stats = tuple(SolverStats(**s) for s in raw["stats"])
    if scalar:
        return profiles[0], stats[0]
    return profiles, stats


def axisym(delta, tau: Optional[float] = None, nu: float = 0.3) -> Axisym:
    """The axisymmetric (unwrinkled) shell at depth Δ = δR/ℓ_p² (a number or a 1-D array).

    ``tau=None``: the membrane model (τ = ∞, SI eqs. fvk1:mem, fvk2:mem), in which the hoop
    stress may turn compressive beyond Δ_c ≈ 2.52; a number τ = pR²/(Et·B)^{1/2} > 0: the
    model with bending (SI eqs. fvk1:p>0, fvk2:p>0). ``nu`` (in (−1, 0.5)) enters the
    radial displacement only.
    """
    d, scalar = _depths(delta)
    t = None if tau is None else _number(tau, "tau")
    raw = _native.axisym(d, t, _number(nu, "nu"))
    zone = np.column_stack([raw["zone_inner"], raw["zone_outer"]])
    if scalar:
        zone = None if np.isnan(zone[0, 0]) else (float(zone[0, 0]), float(zone[0, 1]))
    profiles, stats = _per_point(raw, scalar)
    force = _one(raw["force"], scalar)
    return Axisym(
        delta=_one(raw["delta"], scalar),
        tau=t,
        nu=float(nu),
        force=force,
        stiffness=_one(raw["force"] / raw["delta"], scalar),
        hoop_min=_one(raw["hoop_min"], scalar),
        rho_hoop_min=_one(raw["rho_hoop_min"], scalar),
        compressive_zone=zone,
        profiles=profiles,
        stats=stats,
    )


def onset(tau: Optional[float] = None, nu: float = 0.3) -> Onset:
    """The onset of hoop compression of the axisymmetric shell: Δ_c, ρ_c and F(Δ_c).

    ``tau=None``: the membrane model (the paper: Δ_c ≈ 2.52, r_c ≈ 0.58ℓ_p); a number: the
    model with bending at that τ. (This is where the hoop stress first vanishes, the onset
    of tension-field theory, not the linear-stability threshold: :func:`stability`.)
    """
    t = None if tau is None else _number(tau, "tau")
    raw = _native.onset(t, _number(nu, "nu"))
    return Onset(tau=t, **raw)


def tension_field(delta, nu: float = 0.3) -> TensionField:
    """The wrinkled shell in tension-field theory (τ = ∞) at depth Δ > Δ_c ≈ 2.52.

    ``delta``: a number or a 1-D array. ``nu`` enters the radial displacement of the
    profiles only (the annulus has 200 points in the profiles).
    """
    d, scalar = _depths(delta)
    raw = _native.tension_field(d, _number(nu, "nu"))
    profiles, stats = _per_point(raw, scalar)
    return TensionField(
        delta=_one(raw["delta"], scalar),
        force=_one(raw["force"], scalar),
        stiffness=_one(raw["force"] / raw["delta"], scalar),
        c=_one(raw["c"], scalar),
        l_inner=_one(raw["l_inner"], scalar),
        l_outer=_one(raw["l_outer"], scalar),
        profiles=profiles,
        stats=stats,
    )


def wrinkles(delta, tau: float, nu: float = 0.3) -> Wrinkles:
    """Energies of the wrinkled shell at depth Δ > Δ_c and the wrinkle number m* that
    minimises the stretching + bending energy of the wrinkles (main text eq. 18), for the
    dimensionless pressure τ (the paper's shell: 52.5). Energies in units of pℓ_p⁴/R."""
    d, scalar = _depths(delta)
    t = _number(tau, "tau")
    raw = _native.wrinkles(d, t, _number(nu, "nu"))
    return Wrinkles(tau=t, nu=float(nu), **{k: _one(v, scalar) for k, v in raw.items()})


def curve(
    depth,
    *,
    young: float = 70e9,
    thickness: float = 0.3e-3,
    radius: float = 1.0,
    poisson: float = 0.3,
    pressure: float = 0.1e6,
) -> Curve:
    """The force on a point indenter against the depth δ (m; a number or a 1-D array) for a
    physical shell: Young's modulus E (Pa), thickness t (m), radius R (m), Poisson's ratio
    ν and pressure p (Pa); defaults: the paper's aluminium sphere (τ ≈ 52.5).

    Each depth is solved by the model of its regime (the shell with bending below the onset
    of wrinkling, tension-field theory above), both by continuation. Warnings on the
    theory's validity are issued as :class:`ValidityWarning` and kept in ``.warnings``.
    """
    d, scalar = _depths(depth, "depth")
    raw = _native.curve(
        d,
        _number(young, "young"),
        _number(thickness, "thickness"),
        _number(radius, "radius"),
        _number(poisson, "poisson"),
        _number(pressure, "pressure"),
    )
    for w in raw["warnings"]:
        _warnings.warn(w, ValidityWarning, stacklevel=2)

    def wrinkled_only(column):
        if not scalar:
            return column
        return None if np.isnan(column[0]) else float(column[0])

    regime = np.array(raw["regime"], dtype=str)
    return Curve(
        depth=_one(raw["depth"], scalar),
        delta=_one(raw["delta"], scalar),
        force=_one(raw["force"], scalar),
        stiffness=_one(raw["force"] / raw["depth"], scalar),
        regime=str(regime[0]) if scalar else regime,
        l_inner=wrinkled_only(raw["l_inner"]),
        l_outer=wrinkled_only(raw["l_outer"]),
        wrinkle_number=wrinkled_only(raw["wrinkle_number"]),
        scales=Scales(young=young, thickness=thickness, radius=radius, poisson=poisson, pressure=pressure),
        linear_stiffness=raw["linear_stiffness"],
        wrinkled_stiffness=raw["wrinkled_stiffness"],
        onset_depth=raw["onset_depth"],
        onset_delta=raw["onset_delta"],
        onset_force=raw["onset_force"],
        onset_criterion=raw["onset_criterion"],
        warnings=tuple(raw["warnings"]),
    )


def stability(tau) -> Stability:
    """The onset of wrinkling by the linear stability of the axisymmetric shell with
    bending, as ``shellindent stability``: Δ_c(τ) = min over integer m ≥ 2 of the neutral
    depth Δ_n(m; τ), the wrinkle number m_c, the continuous minimum (m real) and the
    hoop-stress onset of the same state.

    ``tau``: τ = pR²/(Et·B)^{1/2} in (4, 1e6] (the paper's shell: 52.5), a number or a 1-D
    array (solved in increasing τ, each from the previous one). Takes about 0.5 s of CPU
    per τ up to τ ≈ 400 and ≈ 10 s at τ = 1e3 (measured on a 2-core machine).
    """
    t, scalar = _depths(tau, "tau")
    raw = _native.stability(t)
    neutral = tuple(zip(raw["neutral_m"], raw["neutral_delta"]))
    m_c = np.asarray(raw["m_c"], dtype=np.int64)
    eigen = np.asarray(raw["eigen_solves"], dtype=np.int64)
    base = np.asarray(raw["base_solves"], dtype=np.int64)
    return Stability(
        tau=_one(raw["tau"], scalar),
        delta_c=_one(raw["delta_c"], scalar),
        m_c=int(m_c[0]) if scalar else m_c,
        m_c_continuous=_one(raw["m_c_continuous"], scalar),
        delta_c_continuous=_one(raw["delta_c_continuous"], scalar),
        hoop_onset=_one(raw["hoop_onset"], scalar),
        neutral=neutral[0] if scalar else neutral,
        eigen_solves=int(eigen[0]) if scalar else eigen,
        base_solves=int(base[0]) if scalar else base,
    )


def fit(
    depth,
    force,
    *,
    radius: float,
    sigma=None,
    poisson: float = 0.3,
    thickness: Optional[float] = None,
    unknowns: Union[str, Tuple[str, ...], list] = ("p", "Et"),
    pressure: Optional[float] = None,
    stretching: Optional[float] = None,
    young: Optional[float] = None,
    offset: float = 0.0,
    join: str = "continuous",
    onset_delta: Optional[float] = None,
    cache: Union[bool, str, "_os.PathLike[str]"] = True,
) -> Fit:
    """Fit a measured force–depth curve of point indentation with the theory of the
    pressurized shell, as ``shellindent fit`` does: estimates of the pressure p, the
    stretching stiffness Et and a contact-point offset δ₀, with 95 % intervals (profile
    likelihood and covariance) and the residuals.

    ``depth`` (m, increasing) and ``force`` (N, ≥ 0): 1-D arrays of equal length;
    ``sigma``: per-point force uncertainties (N, one standard deviation), or None to
    estimate the scatter from the residuals. ``radius`` R (m, required); ``poisson`` ν in
    (−1, 0.5); ``thickness`` t (m) if known: the model with bending at
    τ = pR²√(12(1−ν²))/(Et·t), and E = Et/t reported; without it the membrane limit τ = ∞.
    ``unknowns``: among ``p``, ``Et``, ``offset`` (a sequence or ``"p,Et"``).
    ``pressure`` (Pa), ``stretching`` (Et, N/m) or ``young`` (E, Pa, with ``thickness``),
    ``offset`` (m): held if not fitted, else the start. ``join``: ``continuous`` (the
    tension-field force shifted to meet the axisymmetric one at the onset) or ``switch``;
    ``onset_delta``: the depth Δ (2.5196 to 4.4) where the tension-field branch takes over,
    with ``thickness`` only. ``cache``: True caches the model tables where the program does
    ($SHELLINDENT_CACHE, else $XDG_CACHE_HOME/shellindent, else ~/.cache/shellindent), a
    folder caches them there, False keeps them in memory; either way they are built once
    per process.

    Bad input, and a curve that cannot fix the unknowns, raise ``ValueError`` with the
    program's message (a bad point is named by its 1-based number: ``data:3: …``); a fit
    that does not converge raises :class:`ConvergenceError`. Warnings on the theory's
    validity are issued as :class:`ValidityWarning` and kept in ``.warnings``.
    """
    d, _ = _depths(depth, "depth")
    f, _ = _depths(force, "force")
    sg = None if sigma is None else _depths(sigma, "sigma")[0]
    if isinstance(unknowns, str):
        names = [u for u in unknowns.split(",")]
    else:
        names = [str(u) for u in unknowns]
    opt = lambda v, name: None if v is None else _number(v, name)  # noqa: E731
    if cache is True or cache is False:
        cache_dir, use_cache = None, bool(cache)
    else:
        cache_dir, use_cache = _os.fspath(cache), True
    raw = _native.fit(
        d, f, sg, _number(radius, "radius"), _number(poisson, "poisson"),
        opt(thickness, "thickness"), names, opt(pressure, "pressure"),
        opt(stretching, "stretching"), opt(young, "young"), _number(offset, "offset"),
        str(join), opt(onset_delta, "onset_delta"), cache_dir, use_cache,
    )
    for w in raw["warnings"]:
        _warnings.warn(w, ValidityWarning, stacklevel=2)
    estimates = {}
    for e in raw["estimates"]:
        estimates[e["name"]] = Estimate(**e)
    return Fit(
        pressure=raw["pressure"],
        stretching=raw["stretching"],
        young=raw["young"],
        offset=raw["offset"],
        tau=raw["tau"],
        l_p=raw["l_p"],
        estimates=estimates,
        chi2=raw["chi2"],
        dof=raw["dof"],
        reduced_chi2=raw["reduced_chi2"],
        residual_scatter=raw["residual_scatter"],
        sigma_given=raw["sigma_given"],
        correlation=np.asarray(raw["correlation"], dtype=np.float64),
        depth=raw["depth"],
        force=raw["force"],
        model=raw["model"],
        residual=raw["residual"],
        normalized_residual=raw["normalized_residual"],
        delta=raw["delta"],
        regime=np.array(raw["regime"], dtype=str),
        iterations=raw["iterations"],
        evaluations=raw["evaluations"],
        interpolation_error=raw["interpolation_error"],
        onset_depth=raw["onset_depth"],
        warnings=tuple(raw["warnings"]),
    )


def _check_finite(value, key: str) -> None:
    """A NaN, an infinity or a None in a configuration dict is a ValueError naming its key
    (JSON and TOML, the way to the simulator, have no NaN; TOML has no null)."""
    if value is None:
        raise ValueError(f"`{key}` = None: give a value, or leave the key out for its default")
    if isinstance(value, dict):
        for k, v in value.items():
            _check_finite(v, f"{key}.{k}" if key else str(k))
    elif isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            _check_finite(v, f"{key}[{i}]")
    elif isinstance(value, float) and not np.isfinite(value):
        raise ValueError(f"invalid value {value} for `{key}`: a finite number")


def _print_progress(step: int, steps: int, depth: float, force: float) -> None:
    tty = _sys.stderr.isatty()
    start, end = ("\r", "\n" if step == steps else "") if tty else ("", "\n")
    line = f"simulate: load step {step}/{steps}, δ = {depth:.4e} m, f = {force:.4e} N"
    print(start + line, end=end, file=_sys.stderr, flush=True)


def simulate(
    config: Union[Dict[str, Any], str, "_os.PathLike[str]"],
    out: Union[None, str, "_os.PathLike[str]"] = None,
    progress: Union[bool, Callable[[int, int, float, float], Any]] = True,
) -> Simulation:
    """Simulate the inflation and point indentation of a thin elastic shell (geometrically
    nonlinear Kirchhoff–Love shell on a triangle mesh), as ``shellindent simulate`` does.

    ``config``: a dict with the sections of the program's TOML configuration (``shell``,
    ``mesh``, ``indent``, ``solver``, ``stability``; SI units; unknown keys are a ValueError, missing ones
    take the paper's shell), or the path of such a TOML file. ``out``: a folder for the
    program's files, written by the program's writers (force.csv; wrinkles.csv, the
    measurements per load step, also returned as arrays; per step profile_NNNN.csv and
    spectrum_NNNN.csv, per ring; step_NNNN.vtu and simulation.pvd for ParaView;
    summary.json), or None to write nothing. ``progress``: True prints one line per load step to stderr,
    False nothing, a callable is called as ``progress(step, steps, depth_m, force_n)``.
    A step the Newton solver cannot converge raises :class:`ConvergenceError` with its
    statistics (``.stats``: status, iterations, residual, step, depth in m).
    (Unlike the program, a run here does not resume from a checkpoint.)
    """
    if isinstance(config, dict):
        _check_finite(config, "")
        try:
            text = _json.dumps(config, allow_nan=False)
        except (TypeError, ValueError) as e:
            raise ValueError(f"the configuration cannot be read: {e}") from None
        source = None
    else:
        path = _os.fspath(config)
        with open(path, encoding="utf-8") as f:
            text = f.read()
        source = path
    if progress is True:
        callback = _print_progress
    elif progress is False or progress is None:
        callback = None
    elif callable(progress):
        callback = progress
    else:
        raise ValueError(f"progress = {progress!r} must be True, False or a callable")
    raw = _native.simulate(text, source, None if out is None else _os.fspath(out), callback)
    return Simulation(
        step=np.asarray(raw["step"], dtype=np.int64),
        depth=raw["depth"],
        force=raw["force"],
        membrane_energy=raw["membrane_energy"],
        bending_energy=raw["bending_energy"],
        volume=raw["volume"],
        delta=raw["delta"],
        force_dimensionless=raw["force_dimensionless"],
        wrinkle_number=raw["wrinkle_number"],
        wrinkle_number_fraction=raw["wrinkle_number_fraction"],
        amplitude=raw["amplitude"],
        amplitude_over_thickness=raw["amplitude_over_thickness"],
        amplitude_radius=raw["amplitude_radius"],
        l_inner_envelope=raw["l_inner_envelope"],
        l_outer_envelope=raw["l_outer_envelope"],
        l_inner_hoop=raw["l_inner_hoop"],
        l_outer_hoop=raw["l_outer_hoop"],
        gas_work=raw["gas_work"],
        lowest_eigenvalue=raw["lowest_eigenvalue"],
        lowest_mode_m=raw["lowest_mode_m"],
        stable=np.asarray(raw["stable"], dtype=bool),
        switched=np.asarray(raw["switched"], dtype=bool),
        onset=raw["onset"],
        newton=tuple(raw["newton"]),
        nodes=raw["nodes"],
        dofs=raw["dofs"],
        config=_json.loads(raw["config"]),
        written=tuple(raw["written"]),
    )


def constants() -> Constants:
    """The constants of the large-indentation limit (λ_O, μ, F/Δ, A, f, λ_I, the universal
    shape and the gas work)."""
    raw = _native.constants()
    raw["shape_sqrt"] = tuple(raw["shape_sqrt"])
    raw["shape_outer"] = tuple(raw["shape_outer"])
    return Constants(**raw)
