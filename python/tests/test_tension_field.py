"""The wrinkled shell against an independent scipy computation (bench/REFERENCE.md,
tension field) and the program's output; the wrinkle energies against the program."""

import numpy as np
import pytest

import shellindent as si
from conftest import reference

REF = {r["Delta"]: r for r in reference("ref_ft_default.jsonl")}


@pytest.fixture(scope="module")
def wrinkled():
    return si.tension_field([5.0, 3.0])


def test_against_scipy(wrinkled):
    # Measured with the sweeps' secant predictor (issue 11), worst at Δ = 5 reached from 3:
    # F 4.8e-9, C 5.4e-8, L_O 2.4e-8, L_I 6.3e-7 (the stated meaning of tol = 1e-6:
    # F ≈ tol/100, L_O ≈ tol/10, L_I ≈ tol); asserted at 3x (as the Rust reference test).
    for i, d in enumerate(wrinkled.delta):
        r = REF[int(d)]
        assert wrinkled.force[i] == pytest.approx(r["F"], rel=1.5e-8)
        assert wrinkled.c[i] == pytest.approx(r["C"], rel=1.6e-7)
        assert wrinkled.l_inner[i] == pytest.approx(r["L_I"], rel=1.9e-6)
        assert wrinkled.l_outer[i] == pytest.approx(r["L_O"], rel=7.2e-8)


def test_profiles_show_the_wrinkled_annulus(wrinkled):
    p = wrinkled.profiles[0]
    li, lo = wrinkled.l_inner[0], wrinkled.l_outer[0]
    inside = (p.rho > li * 1.001) & (p.rho < lo * 0.999)
    assert inside.sum() > 100
    # Tension field: σ_θθ = 0 and Ψ = C in the annulus (σ_rr = C/ρ).
    assert np.abs(p.sigma_tt[inside]).max() < 1e-9
    assert p.psi[inside] == pytest.approx(wrinkled.c[0], rel=1e-9)
    assert p.z[0] == pytest.approx(-5.0, abs=1e-3)


def test_scalar_is_numbers(wrinkled):
    t = si.tension_field(3.0)
    assert isinstance(t.force, float) and isinstance(t.profiles, si.Profiles)
    assert t.force == pytest.approx(wrinkled.force[1], rel=1e-6)
    assert t.stiffness == pytest.approx(t.force / 3.0, rel=1e-15)


def test_the_same_as_the_program(program):
    doc = program("ft", "--delta", "4")
    t = si.tension_field(4.0)
    for key in ["force", "c", "l_inner", "l_outer"]:
        assert getattr(t, key) == pytest.approx(doc[key], rel=1e-13), key
    w = si.wrinkles(4.0, tau=52.5)
    doc = program("wrinkles", "--delta", "4", "--tau", "52.5")
    for key in [
        "force",
        "l_inner",
        "l_outer",
        "gas_work",
        "strain",
        "strain_annulus",
        "stretch_wrinkles",
        "bend_wrinkles",
        "wrinkle_number",
        "scaling_prefactor",
    ]:
        assert getattr(w, key) == pytest.approx(doc[key], rel=1e-13), key


def test_wrinkle_number_scales_with_the_square_root_of_tau():
    """m* = (stretch/bend)^{1/4} with bend ∝ τ⁻² at a fixed tension field: m* ∝ τ^{1/2}
    (main text eq. 18), so at one depth m*(4τ) = 2 m*(τ) exactly."""
    a = si.wrinkles([3.0, 3.5], tau=20.0)
    b = si.wrinkles([3.0, 3.5], tau=80.0)
    assert b.wrinkle_number == pytest.approx(2 * a.wrinkle_number, rel=1e-12)
    assert a.wrinkle_number.shape == (2,)
    assert a.tau == 20.0
