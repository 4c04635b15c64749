"""Scales: the paper's shell, the definitions of the dimensionless variables, arrays."""

import math

import numpy as np
import pytest

import shellindent as si


def test_paper_shell_has_tau_52_5():
    s = si.Scales()  # E = 70 GPa, t = 0.3 mm, R = 1 m, ν = 0.3, p = 0.1 MPa
    assert abs(s.tau - 52.5) < 0.1  # fig. 3 caption: τ ≈ 52.5
    y = 70e9 * 0.3e-3
    b = 70e9 * 0.3e-3**3 / (12 * (1 - 0.3**2))
    assert s.stretching == pytest.approx(y, rel=1e-15)
    assert s.bending == pytest.approx(b, rel=1e-15)
    assert s.l_p == pytest.approx(math.sqrt(0.1e6 / y), rel=1e-15)
    assert s.tau == pytest.approx(0.1e6 / math.sqrt(y * b), rel=1e-15)


def test_conversions_follow_the_definitions():
    e, t, r, nu, p = 2e6, 1e-6, 5e-6, 0.45, 3e3
    s = si.Scales(young=e, thickness=t, radius=r, poisson=nu, pressure=p)
    lp = math.sqrt(p * r**3 / (e * t))
    assert s.l_p == pytest.approx(lp, rel=1e-14)
    delta = 2e-7
    assert s.depth_to_dimensionless(delta) == pytest.approx(e * t * delta / (p * r * r), rel=1e-13)
    assert s.depth_to_si(s.depth_to_dimensionless(delta)) == pytest.approx(delta, rel=1e-14)
    assert s.force_to_si(1.5) == pytest.approx(1.5 * p * lp * lp, rel=1e-14)
    assert s.stiffness_to_si(2.0) == pytest.approx(2.0 * p * r, rel=1e-14)
    assert s.radius_to_si(3.0) == pytest.approx(3.0 * lp, rel=1e-14)
    assert s.energy_to_si(1.0) == pytest.approx(p * lp**4 / r, rel=1e-14)
    assert isinstance(s.force_to_si(1.0), float)


def test_conversions_take_arrays_and_keep_their_shape():
    s = si.Scales()
    d = np.array([[0.01, 0.02], [0.03, 0.04]])
    out = s.depth_to_dimensionless(d)
    assert isinstance(out, np.ndarray) and out.shape == (2, 2)
    assert out[1, 1] == pytest.approx(s.depth_to_dimensionless(0.04), rel=1e-15)
    assert s.force_to_si([1, 2, 3]).shape == (3,)


@pytest.mark.parametrize(
    "kw, name",
    [
        ({"young": -1.0}, "Young"),
        ({"thickness": 0.0}, "thickness"),
        ({"radius": float("nan")}, "radius"),
        ({"pressure": 0.0}, "pressure"),
        ({"poisson": 0.5}, "Poisson"),
        ({"thickness": 2.0}, "thickness"),
    ],
)
def test_a_non_physical_shell_is_a_value_error_naming_it(kw, name):
    with pytest.raises(ValueError, match=name) as e:
        si.Scales(**kw)
    assert "accepted range" in str(e.value)
    assert "\n" not in str(e.value)
