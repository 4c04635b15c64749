"""The force curve of a physical shell in SI units: the same as the dimensionless models
through Scales, the linear and wrinkled stiffnesses from their closed forms, the regimes in
order, the warnings, and the program's output."""

import math

import numpy as np
import pytest

import shellindent as si


def linear_stiffness(tau):
    """F/Δ as Δ → 0 with bending: π s/artanh s, s = (1 − 16/τ²)^{1/2} (τ > 4)."""
    s = math.sqrt(1.0 - 16.0 / tau**2)
    return math.pi * s / math.atanh(s)


@pytest.fixture(scope="module")
def paper():
    # Out of order on purpose; the paper's aluminium sphere (τ ≈ 52.45).
    return si.curve([0.03, 2e-5, 0.005])


def test_scalars_of_the_paper_shell(paper):
    s = si.Scales()
    p, r = 0.1e6, 1.0
    assert paper.scales.tau == pytest.approx(s.tau, rel=1e-15)
    assert paper.linear_stiffness == pytest.approx(linear_stiffness(s.tau) * p * r, rel=1e-12)
    assert paper.wrinkled_stiffness == pytest.approx(si.constants().stiffness * p * r, rel=1e-12)
    assert paper.onset_depth == pytest.approx(s.depth_to_si(paper.onset_delta), rel=1e-14)
    # The hoop-stress onset with bending at τ = 52.45 (measured 2.48081) lies below the
    # membrane's 2.5196: bending moves it down (README worked example: Δ_c = 2.48081).
    assert 2.3 < paper.onset_delta < si.onset().delta_c
    assert paper.onset_criterion == "HoopStress"
    assert paper.warnings == ()


def test_regimes_in_order_and_the_models_through_scales(paper):
    assert list(paper.depth) == [0.03, 2e-5, 0.005]
    assert list(paper.regime) == ["wrinkled", "linear", "axisymmetric"]
    s = si.Scales()
    # Below the onset: the shell with bending at τ; above: the tension field. Through Scales
    # the SI curve is the dimensionless models' (to the solver tolerance, 1e-6: the curve
    # continues from its other depths, the calls here start cold).
    bent = si.axisym(s.depth_to_dimensionless(0.005), tau=s.tau)
    assert paper.force[2] == pytest.approx(s.force_to_si(bent.force), rel=1e-6)
    ft = si.tension_field(s.depth_to_dimensionless(0.03))
    assert paper.force[0] == pytest.approx(s.force_to_si(ft.force), rel=1e-6)
    assert paper.l_inner[0] == pytest.approx(s.radius_to_si(ft.l_inner), rel=1e-6)
    assert paper.l_outer[0] == pytest.approx(s.radius_to_si(ft.l_outer), rel=1e-6)
    assert np.isnan(paper.l_inner[1:]).all() and np.isnan(paper.wrinkle_number[1:]).all()
    assert paper.stiffness == pytest.approx(paper.force / paper.depth, rel=1e-15)
    # The linear regime: f/δ within 1 % of k(τ) pR.
    assert paper.stiffness[1] == pytest.approx(paper.linear_stiffness, rel=0.01)


def test_scalar_depth():
    c = si.curve(0.002)
    assert isinstance(c.force, float) and c.regime == "axisymmetric"
    assert c.l_inner is None and c.wrinkle_number is None


def test_thick_shell_warns():
    # t/R = 0.05: τ = pR²/(Et·B)^{1/2} ≈ 2.2, not ≫ 1.
    with pytest.warns(si.ValidityWarning, match="not ≫ 1"):
        c = si.curve(1e-4, young=1e6, thickness=0.05, radius=1.0, pressure=1e3)
    assert c.scales.tau < 10 and any("not ≫ 1" in w for w in c.warnings)


@pytest.mark.parametrize(
    "kw, needle",
    [
        ({"depth": -0.01}, "δ = -0.01 m"),
        ({"depth": [0.01, float("nan")]}, "δ = NaN m"),
        ({"depth": 0.01, "young": -1.0}, "Young's modulus"),
        ({"depth": 0.01, "poisson": 0.6}, "Poisson's ratio"),
        ({"depth": 0.01, "thickness": 2.0}, "thickness"),
    ],
)
def test_bad_input(kw, needle):
    with pytest.raises(ValueError) as e:
        si.curve(**kw)
    msg = str(e.value)
    assert needle in msg and "accepted range" in msg and "\n" not in msg


def test_the_same_as_the_program(program):
    doc = program("curve", "--depth", "0.002:0.1:5")
    pts = doc["points"]
    # the program's own depths (a range and np.linspace may differ in the last bit)
    c = si.curve(np.array([p["depth"] for p in pts]))
    assert list(c.depth) == pytest.approx([p["depth"] for p in pts], rel=1e-15)
    # The same numbers to the last bit, whatever this process solved before (a difference
    # of 3e-10 once seen here came from an extension module built at an older commit than
    # the program; crates/cli/tests/call_history.rs checks the property in Rust).
    assert list(c.force) == [p["force"] for p in pts]
    assert list(c.regime) == [p["regime"] for p in pts]
    for i, p in enumerate(pts):
        if p["l_inner"] is None:
            assert np.isnan(c.l_inner[i]) and np.isnan(c.wrinkle_number[i])
        else:
            assert c.l_inner[i] == p["l_inner"]
            assert c.l_outer[i] == p["l_outer"]
            assert round(c.wrinkle_number[i]) == p["wrinkle_number"]
    assert c.onset_depth == pytest.approx(doc["onset_depth"], rel=1e-13)
    assert c.linear_stiffness == pytest.approx(doc["linear_stiffness"], rel=1e-13)
