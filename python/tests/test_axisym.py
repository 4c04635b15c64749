"""The axisymmetric shell against an independent scipy computation (bench/REFERENCE.md,
section B) and the linear stiffness with bending (section C, closed form)."""

import json

import numpy as np
import pytest

import shellindent as si
from conftest import reference

REF = reference("ref_axisym_default.json")


@pytest.fixture(scope="module")
def membrane():
    # Deliberately out of order: the result must come back in the caller's order.
    return si.axisym([4.0, 1.0, 2.0])


def test_membrane_force_against_scipy(membrane):
    # Measured (sixth-order method since issue 11, one continuation 1 → 2 → 4 at the default
    # tol 1e-6): 1.3e-10 (Δ = 1), 1.5e-10 (2), 3.9e-9 (4: the mesh comes from Δ = 2, below the
    # onset, where the compressive dip does not exist yet; a cold solve at 4 gives 1.3e-9).
    # Bound 3× the worst; the stated accuracy of F is tol/100 = 1e-8.
    assert list(membrane.delta) == [4.0, 1.0, 2.0]
    for d, f in zip(membrane.delta, membrane.force):
        assert f == pytest.approx(REF["F"][str(int(d))], rel=1.2e-8)
    assert membrane.stiffness == pytest.approx(membrane.force / membrane.delta, rel=1e-15)


def test_membrane_compressive_zone_against_scipy(membrane):
    zone = membrane.compressive_zone
    assert zone.shape == (3, 2)
    # Measured at Δ = 4 on the continuation's mesh (see above): 1.8e-8 (zone ends), 2.8e-7
    # (min σ_θθ; 4.5e-9 from a cold solve, 7e-12 at --tol 1e-7), 5.8e-8 (its position);
    # bounds 3× those, below the tolerance 1e-6 the solver is asked for.
    assert zone[0] == pytest.approx(REF["annulus_4"], rel=5.4e-8)
    assert membrane.hoop_min[0] == pytest.approx(REF["min_sigma_tt_4"][1], rel=8.3e-7)
    assert membrane.rho_hoop_min[0] == pytest.approx(REF["min_sigma_tt_4"][0], rel=1.7e-7)
    # Below the onset Δ_c ≈ 2.52 the hoop stress stays tensile: no zone (NaN rows).
    assert np.isnan(zone[1:]).all()
    assert (membrane.hoop_min[1:] > 0).all()


def test_membrane_onset_against_scipy():
    o = si.onset()
    # Measured: 1.7e-9 (Δ_c), 6.3e-9 (ρ_c), 1.4e-9 (F_c).
    assert o.delta_c == pytest.approx(REF["Delta_c"], rel=5e-9)
    assert o.rho_c == pytest.approx(REF["rho_c"], rel=2e-8)
    assert o.force_c == pytest.approx(REF["F_c"], rel=5e-9)
    assert o.tau is None


def test_scalar_depth_gives_numbers_and_one_profile():
    a = si.axisym(1.0)
    assert isinstance(a.force, float) and isinstance(a.delta, float)
    assert a.compressive_zone is None
    p = a.profiles
    assert isinstance(p, si.Profiles)
    n = len(p.rho)
    assert n > 10 and all(len(getattr(p, k)) == n for k in ("z", "slope", "psi", "sigma_rr", "sigma_tt", "u_r"))
    assert np.all(np.diff(p.rho) > 0)
    # The depth is imposed at the indenter, Z(0) = −Δ (the first node is at ρ ≈ 1e-4, where
    # the point-load core rises like ρ^{2/3}), and the far field is flat.
    assert p.z[0] == pytest.approx(-1.0, abs=1e-2)
    assert abs(p.z[-1]) < 1e-6
    assert a.stats.status == "Converged"
    assert a.stats.max_rms_residual < 1e-6


@pytest.mark.parametrize("tau", [5.0, 10.0, 52.5])
def test_linear_stiffness_with_bending(tau):
    """F/Δ → π s/artanh s, s = (1 − 16/τ²)^{1/2} (module doc of `bending`), checked against
    the scipy quadrature of its Hankel-transform integral (bench/ref_stiffness.jsonl).
    F/Δ = k(1 − aΔ + O(Δ²)): the Richardson extrapolation 2k(Δ) − k(2Δ) at Δ = 1e-3
    removes the linear term (alone, k(1e-3) is 3–6e-4 off)."""
    k = next(r["F_over_Delta_quad"] for r in reference("ref_stiffness.jsonl") if r["tau"] == tau)
    a = si.axisym(np.array([1e-3, 2e-3]), tau=tau)
    assert a.tau == tau and isinstance(a.force, np.ndarray)
    extrapolated = 2 * a.stiffness[0] - a.stiffness[1]
    # Measured: 1.3e-6 (τ = 5), 2.9e-8 (τ = 10), 2.1e-6 (τ = 52.5).
    assert extrapolated == pytest.approx(k, rel=6e-6)
    assert not a.stiffness[0] == pytest.approx(k, rel=1e-4)


def test_array_equals_scalar_solves():
    arr = si.axisym([1.5, 0.5], tau=52.5)
    for i, d in enumerate([1.5, 0.5]):
        one = si.axisym(d, tau=52.5)
        assert arr.force[i] == pytest.approx(one.force, rel=1e-6)
        assert isinstance(arr.profiles, tuple) and len(arr.profiles) == 2


def test_empty_array_gives_empty_result():
    a = si.axisym(np.array([]), tau=52.5)
    assert a.force.shape == (0,) and a.profiles == () and a.compressive_zone.shape == (0, 2)


def test_the_same_as_the_program(program, membrane):
    doc = program("axisym", "--delta", "4")
    one = si.axisym(4.0)
    assert one.force == pytest.approx(doc["force"], rel=1e-13)
    assert one.hoop_min == pytest.approx(doc["hoop_min"], rel=1e-13)
    assert list(one.compressive_zone) == pytest.approx(doc["compressive_zone"], rel=1e-13)
    assert one.stats.nodes == doc["solver"]["nodes"]
    docs = program("axisym", "--delta", "0.5,1.5", "--tau", "52.5")
    arr = si.axisym([0.5, 1.5], tau=52.5)
    assert list(arr.force) == pytest.approx([d["force"] for d in docs], rel=1e-13)
    onset = program("axisym", "--onset", "--tau", "52.5")
    o = si.onset(tau=52.5)
    assert o.delta_c == pytest.approx(onset["delta_c"], rel=1e-13)
    assert o.rho_c == pytest.approx(onset["rho_c"], rel=1e-13)
