#!/usr/bin/env python3
"""scipy.integrate.solve_bvp on the problems of scipy's own test suite
(scipy/integrate/tests/test_bvp.py) plus Bratu's problem (both branches).

Exact definitions (equations, intervals, BCs, initial meshes and guesses,
closed forms, solve_bvp arguments) are listed in bench/PROBLEMS.md; the Rust
example `cargo run --release -p shellindent-bvp --example bench` implements
the identical problems and prints JSON lines of the same shape.

Output: one JSON line per problem
  {"problem", "median_s", "repeats", "nodes", "max_error", "status", ...extras}
  max_error     : max |y[0] - y_exact| on 1001 uniform points of the interval
                  (for "big": max over all even components y[0], y[2], ...)
  max_error_all : same, over all components (derivatives included)
  param_error   : |p - p_exact| (sturm_liouville only)
  median_s      : median wall time of the solve_bvp call alone (perf_counter)

Usage: python3 bench/scipy_bvp.py [--repeat N] [--tol 1e-6] [--only NAME ...]
"""
import argparse
import json
import statistics
import sys
import time

import numpy as np
from scipy.integrate import solve_bvp
from scipy.optimize import brentq
from scipy.special import erf

# ---------------------------------------------------------------- exp
def exp_fun(x, y):
    return np.vstack((y[1], y[0]))


def exp_fun_jac(x, y):
    df_dy = np.empty((2, 2, x.shape[0]))
    df_dy[0, 0] = 0
    df_dy[0, 1] = 1
    df_dy[1, 0] = 1
    df_dy[1, 1] = 0
    return df_dy


def exp_bc(ya, yb):
    return np.hstack((ya[0] - 1, yb[0]))


def exp_bc_jac(ya, yb):
    return np.array([[1, 0], [0, 0]]), np.array([[0, 0], [1, 0]])


def exp_exact(x):
    c = 1 - np.exp(-2)
    return np.vstack(((np.exp(-x) - np.exp(x - 2)) / c,
                      (-np.exp(-x) - np.exp(x - 2)) / c))


# ---------------------------------------------------------------- Sturm-Liouville
def sl_fun(x, y, p):
    return np.vstack((y[1], -p[0] ** 2 * y[0]))


def sl_fun_jac(x, y, p):
    n, m = y.shape
    df_dy = np.empty((n, 2, m))
    df_dy[0, 0] = 0
    df_dy[0, 1] = 1
    df_dy[1, 0] = -p[0] ** 2
    df_dy[1, 1] = 0
    df_dp = np.empty((n, 1, m))
    df_dp[0, 0] = 0
    df_dp[1, 0] = -2 * p[0] * y[0]
    return df_dy, df_dp


def sl_bc(ya, yb, p):
    return np.hstack((ya[0], yb[0], ya[1] - p[0]))


def sl_bc_jac(ya, yb, p):
    dbc_dya = np.zeros((3, 2))
    dbc_dya[0, 0] = 1
    dbc_dya[2, 1] = 1
    dbc_dyb = np.zeros((3, 2))
    dbc_dyb[1, 0] = 1
    dbc_dp = np.zeros((3, 1))
    dbc_dp[2, 0] = -1
    return dbc_dya, dbc_dyb, dbc_dp


def sl_exact(x):  # eigenvalue p = 1
    return np.vstack((np.sin(x), np.cos(x)))


# ---------------------------------------------------------------- Emden
def emden_fun(x, y):
    return np.vstack((y[1], -y[0] ** 5))


def emden_fun_jac(x, y):
    df_dy = np.empty((2, 2, x.shape[0]))
    df_dy[0, 0] = 0
    df_dy[0, 1] = 1
    df_dy[1, 0] = -5 * y[0] ** 4
    df_dy[1, 1] = 0
    return df_dy


def emden_bc(ya, yb):
    return np.array([ya[1], yb[0] - (3 / 4) ** 0.5])


def emden_bc_jac(ya, yb):
    return np.array([[0, 1], [0, 0]]), np.array([[0, 0], [1, 0]])


def emden_exact(x):
    return np.vstack(((1 + x ** 2 / 3) ** -0.5, -(x / 3) * (1 + x ** 2 / 3) ** -1.5))


EMDEN_S = np.array([[0, 0], [0, -2]])

# ---------------------------------------------------------------- big
BIG_N = 30


def big_fun(x, y):
    f = np.zeros_like(y)
    f[::2] = y[1::2]
    return f


def big_bc(ya, yb):
    return np.hstack((ya[::2], yb[::2] - 1))


def big_exact(x):
    y = np.ones((2 * BIG_N, x.size))
    y[::2] = x
    return y


# ---------------------------------------------------------------- shock
SHOCK_EPS = 1e-3


def shock_fun(x, y):
    eps = SHOCK_EPS
    return np.vstack((
        y[1],
        -(x * y[1] + eps * np.pi ** 2 * np.cos(np.pi * x) +
          np.pi * x * np.sin(np.pi * x)) / eps
    ))


def shock_bc(ya, yb):
    return np.array([ya[0] + 2, yb[0]])


def shock_exact(x):
    k = np.sqrt(2 * SHOCK_EPS)
    return np.vstack((np.cos(np.pi * x) + erf(x / k) / erf(1 / k),
                      -np.pi * np.sin(np.pi * x)
                      + 2 / np.sqrt(np.pi) / k * np.exp(-(x / k) ** 2) / erf(1 / k)))


# ---------------------------------------------------------------- nonlinear BC
NL = dict(kappa=1.64, ioA=0.01, ioC=1.0e-4, V=0.5, f=38.9)


def nonlin_bc_fun(x, y):
    return np.stack([y[1], np.zeros_like(x)])


def nonlin_bc_bc(ya, yb):
    phiA, phipA = ya
    phiC, phipC = yb
    kappa, ioA, ioC, V, f = NL["kappa"], NL["ioA"], NL["ioC"], NL["V"], NL["f"]
    hA = 0.0 - phiA - 0.0
    iA = ioA * (np.exp(f * hA) - np.exp(-f * hA))
    res0 = iA + kappa * phipA
    hC = V - phiC - 1.0
    iC = ioC * (np.exp(f * hC) - np.exp(-f * hC))
    res1 = iC - kappa * phipC
    return np.array([res0, res1])


def _nonlin_exact_coeffs():
    """phi = c0 + s x exactly (Laplace); the two BCs give two equations for
    (c0, s).  res0 gives s(c0) = 2 ioA sinh(f c0)/kappa; substitute into res1
    and root-find c0.  (The test file's closed form -0.13426436116763119 -
    1.1308709 x carries only 8 digits in the slope.)"""
    kappa, ioA, ioC, V, f = NL["kappa"], NL["ioA"], NL["ioC"], NL["V"], NL["f"]
    L = 0.1

    def s_of(c0):
        return 2 * ioA * np.sinh(f * c0) / kappa

    def g(c0):
        s = s_of(c0)
        hC = V - (c0 + s * L) - 1.0
        return 2 * ioC * np.sinh(f * hC) - kappa * s

    c0 = brentq(g, -0.2, -0.1, xtol=1e-17, rtol=1e-15)
    return c0, s_of(c0)


NL_C0, NL_S = _nonlin_exact_coeffs()


def nonlin_exact(x):
    return np.vstack((NL_C0 + NL_S * x, NL_S * np.ones_like(x)))


# ---------------------------------------------------------------- Bratu
def bratu_fun(x, y):
    return np.vstack((y[1], -np.exp(y[0])))


def bratu_bc(ya, yb):
    return np.array([ya[0], yb[0]])


def _bratu_thetas():
    g = lambda t: t - np.sqrt(2) * np.cosh(t / 4)
    return (brentq(g, 0.0, 4.0, xtol=1e-16, rtol=1e-15),
            brentq(g, 4.0, 20.0, xtol=1e-16, rtol=1e-15))


BRATU_THETA_LOWER, BRATU_THETA_UPPER = _bratu_thetas()


def bratu_exact_factory(theta):
    def exact(x):
        return np.vstack((-2 * np.log(np.cosh((x - 0.5) * theta / 2) / np.cosh(theta / 4)),
                          -theta * np.tanh((x - 0.5) * theta / 2)))
    return exact


# ---------------------------------------------------------------- registry
def _mesh(a, b, n):
    return np.linspace(a, b, n)


def problems():
    P = {}
    x = _mesh(0, 1, 5)
    P["exp"] = dict(fun=exp_fun, bc=exp_bc, x=x, y=np.zeros((2, x.size)),
                    kw=dict(fun_jac=exp_fun_jac, bc_jac=exp_bc_jac),
                    exact=exp_exact, sol_rows=[0])
    x = _mesh(0, np.pi, 5)
    P["sturm_liouville"] = dict(fun=sl_fun, bc=sl_bc, x=x, y=np.ones((2, x.size)),
                                kw=dict(p=[0.5], fun_jac=sl_fun_jac, bc_jac=sl_bc_jac),
                                exact=sl_exact, sol_rows=[0], p_exact=[1.0])
    x = _mesh(0, 1, 10)
    y = np.empty((2, 10))
    y[0] = (3 / 4) ** 0.5
    y[1] = 1e-4
    P["emden"] = dict(fun=emden_fun, bc=emden_bc, x=x, y=y,
                      kw=dict(S=EMDEN_S, fun_jac=emden_fun_jac, bc_jac=emden_bc_jac),
                      exact=emden_exact, sol_rows=[0])
    x = _mesh(-1, 1, 5)
    P["shock"] = dict(fun=shock_fun, bc=shock_bc, x=x, y=np.zeros((2, x.size)),
                      kw={}, exact=shock_exact, sol_rows=[0])
    x = _mesh(0, 1, 5)
    P["big"] = dict(fun=big_fun, bc=big_bc, x=x, y=np.zeros((2 * BIG_N, x.size)),
                    kw={}, exact=big_exact, sol_rows=list(range(0, 2 * BIG_N, 2)))
    x = _mesh(0, 0.1, 5)
    P["nonlinear_bc"] = dict(fun=nonlin_bc_fun, bc=nonlin_bc_bc, x=x, y=np.zeros((2, x.size)),
                             kw={}, exact=nonlin_exact, sol_rows=[0])
    x = _mesh(0, 1, 5)
    P["bratu_lower"] = dict(fun=bratu_fun, bc=bratu_bc, x=x, y=np.zeros((2, x.size)),
                            kw={}, exact=bratu_exact_factory(BRATU_THETA_LOWER), sol_rows=[0])
    yb = np.zeros((2, x.size))
    yb[0] = 3.0
    P["bratu_upper"] = dict(fun=bratu_fun, bc=bratu_bc, x=x, y=yb,
                            kw={}, exact=bratu_exact_factory(BRATU_THETA_UPPER), sol_rows=[0])
    return P


def run_problem(name, spec, tol, repeat, max_nodes):
    kw = dict(spec["kw"])
    times = []
    sol = None
    for _ in range(repeat):
        x0 = spec["x"].copy()
        y0 = spec["y"].copy()
        t0 = time.perf_counter()
        sol = solve_bvp(spec["fun"], spec["bc"], x0, y0, tol=tol, bc_tol=tol,
                        max_nodes=max_nodes, **kw)
        times.append(time.perf_counter() - t0)
    a, b = spec["x"][0], spec["x"][-1]
    xf = np.linspace(a, b, 1001)
    yf = sol.sol(xf)
    ye = spec["exact"](xf)
    err_rows = np.abs(yf - ye)
    out = {
        "problem": name,
        "median_s": statistics.median(times),
        "repeats": repeat,
        "nodes": int(sol.x.size),
        "max_error": float(np.max(err_rows[spec["sol_rows"]])),
        "status": int(sol.status),
        "max_error_all": float(np.max(err_rows)),
        "max_rms_residual": float(np.max(sol.rms_residuals)) if sol.rms_residuals is not None else None,
        "min_s": min(times),
        "impl": "scipy-" + __import__("scipy").__version__,
        "analytic_jac": "fun_jac" in kw,
    }
    if "p_exact" in spec:
        out["p"] = [float(v) for v in sol.p]
        out["param_error"] = float(np.max(np.abs(np.asarray(sol.p) - spec["p_exact"])))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--tol", type=float, default=1e-6)
    ap.add_argument("--max-nodes", type=int, default=100000)
    ap.add_argument("--only", nargs="*", default=None)
    args = ap.parse_args(argv)
    P = problems()
    names = args.only if args.only else list(P)
    for name in names:
        out = run_problem(name, P[name], args.tol, args.repeat, args.max_nodes)
        print(json.dumps(out), flush=True)


if __name__ == "__main__":
    main()
