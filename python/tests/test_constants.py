"""The constants of the large-indentation limit against their closed forms and the paper."""

import math

import pytest

import shellindent as si


def test_closed_forms_of_the_outer_constants():
    c = si.constants()
    # SI: λ⁴ + 24λ² − 36 = 0, λ_O = [6(√5 − 2)]^{1/2}.
    lam = math.sqrt(6.0 * (math.sqrt(5.0) - 2.0))
    assert c.lambda_outer == pytest.approx(lam, rel=1e-12)
    # SI eq. mu: μ = 2λ³/[3(2 + λ²)]; eq. F: F/(2πΔ) = λ(λ − 2μ)/2.
    mu = 2.0 * lam**3 / (3.0 * (2.0 + lam * lam))
    assert c.mu == pytest.approx(mu, rel=1e-12)
    assert c.stiffness == pytest.approx(math.pi * lam * (lam - 2.0 * mu), rel=1e-12)


def test_the_values_the_paper_prints():
    c = si.constants()
    for got, printed, digits in [
        (c.lambda_outer, 1.19013, 1e-5),
        (c.mu, 0.328944, 1e-6),
        (c.stiffness, 1.990001, 1e-6),
        (c.lambda_inner, 1.16923, 1e-5),
        (c.core_a, -0.696529, 1e-6),
        (c.core_f, 1.81527, 1e-5),
        (c.gas_work, 0.995, 1e-3),
    ]:
        assert abs(got - printed) <= 0.5 * digits, (got, printed)
    assert c.gas_work_mirror == pytest.approx(math.pi / 2, rel=1e-12)


def test_core_constant_from_its_own_equation():
    """A < 0 solves A/(2√(1+A)) = √(1+A) − asin(√−A)/√−A (the analytic continuation of
    A^{-1/2} asinh A^{1/2}); solved here by bisection in Python, independently."""

    def g(a):
        s = math.sqrt(1.0 + a)
        b = math.sqrt(-a)
        return a / (2.0 * s) - s + math.asin(b) / b

    lo, hi = -0.99, -0.3
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if (g(mid) > 0) == (g(lo) > 0):
            lo = mid
        else:
            hi = mid
    a = 0.5 * (lo + hi)
    c = si.constants()
    assert c.core_a == pytest.approx(a, rel=1e-10)
    assert c.core_f == pytest.approx(1.0 / math.sqrt(1.0 + a), rel=1e-10)
    # SI eq. lamI: λ_I = f² μ³/[F/(2πΔ)]².
    ff = c.stiffness / (2.0 * math.pi)
    assert c.lambda_inner == pytest.approx(c.core_f**2 * c.mu**3 / ff**2, rel=1e-12)


def test_the_same_as_the_program(program):
    c = si.constants()
    doc = program("constants")
    for key in ["lambda_outer", "mu", "stiffness", "core_a", "core_f", "lambda_inner", "gas_work"]:
        assert getattr(c, key) == pytest.approx(doc[key], rel=1e-14), key
    assert list(c.shape_sqrt) == pytest.approx(doc["shape_sqrt"], rel=1e-14)
    assert list(c.shape_outer) == pytest.approx(doc["shape_outer"], rel=1e-14)
