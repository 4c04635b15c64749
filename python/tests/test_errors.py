"""Bad input is a ValueError with one line naming the value and the accepted range; a solver
that fails is a ConvergenceError carrying its statistics."""

import numpy as np
import pytest

import shellindent as si


def one_line(e):
    msg = str(e.value)
    assert msg and "\n" not in msg
    return msg


@pytest.mark.parametrize(
    "call, needle",
    [
        (lambda: si.axisym(-1.0), "Δ = -1"),
        (lambda: si.axisym([1.0, float("nan")]), "Δ = NaN"),
        (lambda: si.axisym([1.0, float("inf")], tau=5.0), "Δ = inf"),
        (lambda: si.axisym(0.0, tau=5.0), "Δ = 0"),
        (lambda: si.axisym(1.0, tau=-2.0), "τ = -2"),
        (lambda: si.axisym(1.0, tau=float("nan")), "τ = NaN"),
        (lambda: si.axisym(1.0, nu=0.7), "ν = 0.7"),
        (lambda: si.onset(tau=0.0), "τ = 0"),
        (lambda: si.onset(nu=-1.0), "ν = -1"),
        (lambda: si.tension_field(-3.0), "Δ = -3"),
        (lambda: si.wrinkles(5.0, tau=0.0), "τ = 0"),
        (lambda: si.wrinkles(5.0, tau=52.5, nu=0.5), "ν = 0.5"),
    ],
)
def test_out_of_range_is_a_value_error_naming_the_value(call, needle):
    with pytest.raises(ValueError) as e:
        call()
    msg = one_line(e)
    assert needle in msg and "accepted range" in msg, msg


def test_below_the_onset_the_tension_field_says_where_it_starts():
    with pytest.raises(ValueError) as e:
        si.tension_field(2.0)
    msg = one_line(e)
    assert "not wrinkled at Δ = 2" in msg and "2.5196" in msg


def test_bad_depth_fails_before_any_solve():
    """The whole array is checked first: a bad last depth costs no solve of the others."""
    with pytest.raises(ValueError, match="Δ = -1"):
        si.tension_field([3.0, 4.0, -1.0])


@pytest.mark.parametrize("bad", ["four", [[1.0, 2.0]], {"a": 1}, None])
def test_not_numbers_are_value_errors(bad):
    with pytest.raises(ValueError) as e:
        si.axisym(bad, tau=52.5)
    one_line(e)


def test_a_failed_solve_is_a_convergence_error_with_statistics():
    """The membrane solver cannot start at Δ = 1e-12 (its collocation Jacobian is singular
    to working precision there): a ConvergenceError, not a number."""
    with pytest.raises(si.ConvergenceError) as e:
        si.axisym(np.array([1.0, 1e-12]))
    assert isinstance(e.value, RuntimeError)
    msg = one_line(e)
    assert "did not converge" in msg
    s = e.value.stats
    assert s["status"] != "Converged"
    assert {"nodes", "newton_iterations", "max_rms_residual"} <= set(s)
    assert s["nodes"] > 0
    assert e.value.delta == 1e-12
