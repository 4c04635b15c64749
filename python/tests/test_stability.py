"""The linear-stability onset of wrinkling from Python: the program's `stability --json` on
the same τ, the hoop-stress onset of an independent solver (the bending module's), the
structure of the neutral curve, bad input.

One τ only (26.2, ~15 s on one core): each τ is a search over m of coupled boundary-value
problems seeded by dense eigenvalue solves; more τ would cost as much each."""

import numpy as np
import pytest

import shellindent as si

TAU = 26.2


@pytest.fixture(scope="module")
def onset():
    return si.stability(TAU)


def test_the_same_as_the_program(onset, program):
    prog = program("stability", "--tau", TAU)
    for key in ["tau", "delta_c", "m_c", "m_c_continuous", "delta_c_continuous", "hoop_onset",
                "dense_solves"]:
        assert getattr(onset, key) == prog[key], key
    assert isinstance(onset.m_c, int) and isinstance(onset.delta_c, float)


def test_the_hoop_onset_of_the_bending_module(onset):
    """The same hoop-stress onset from the bending module's own solver and root finder
    (`onset(tau)`): measured 2.9e-11 apart; both solve to 1e-9 relative residual."""
    assert onset.hoop_onset == pytest.approx(si.onset(TAU).delta_c, abs=1e-9)


def test_the_neutral_curve(onset):
    """Δ_c is the least neutral depth over the integers m ≥ 2 computed, at m_c; the
    continuous minimum lies below it within one m; a mode needs hoop compression first
    (Δ_c above the hoop onset)."""
    m, dn = onset.neutral
    assert (np.diff(m) > 0).all() and len(m) >= 3
    ints = np.isclose(m, np.round(m))
    i = np.argmin(np.where(ints, dn, np.inf))
    assert dn[i] == onset.delta_c and m[i] == onset.m_c
    assert onset.delta_c_continuous <= onset.delta_c
    assert abs(onset.m_c_continuous - onset.m_c) < 1.0
    assert onset.delta_c > onset.hoop_onset


@pytest.mark.parametrize(
    "tau, shown", [(4.0, "4"), (2.0, "2"), (float("nan"), "NaN"), (2e6, "2000000"), ([30.0, 2e6], "2000000")]
)
def test_out_of_range_is_a_value_error(tau, shown):
    """The program's message, naming the value (in an array, every τ is checked before the
    first is solved)."""
    with pytest.raises(ValueError) as e:
        si.stability(tau)
    msg = str(e.value)
    assert msg.startswith(f"tau = {shown} is out of range: tau must lie in (4, 1e6]"), msg
    assert "\n" not in msg
