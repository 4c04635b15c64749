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

from dataclasses import dataclass
from typing import Optional, Tuple, Union

import numpy as np

from . import _native
from ._native import ConvergenceError, Scales

__version__ = _native.__version__

__all__ = [
    "Axisym",
    "Constants",
    "ConvergenceError",
    "Onset",
    "Profiles",
    "Scales",
    "SolverStats",
    "TensionField",
    "Wrinkles",
    "axisym",
    "constants",
    "onset",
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
    of tension-field theory, not the linear-stability threshold.)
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


def constants() -> Constants:
    """The constants of the large-indentation limit (λ_O, μ, F/Δ, A, f, λ_I, the universal
    shape and the gas work)."""
    raw = _native.constants()
    raw["shape_sqrt"] = tuple(raw["shape_sqrt"])
    raw["shape_outer"] = tuple(raw["shape_outer"])
    return Constants(**raw)
