#!/usr/bin/env python3
"""Independent reference solution of the axisymmetric membrane-shell indentation
problem (Vella et al. 2015 SI, eqs. fvk1:mem, fvk2:mem; tau = infinity).

Dimensionless equations (rho = r/l_p, Z = R zeta/l_p^2, Psi Airy potential,
sigma_rr = Psi/rho, sigma_thth = Psi'):

  (1/rho)(rho Psi)' - (1/rho)(Psi Z')' = 1 - (F/2pi) delta(rho)/rho
  rho [(1/rho)(rho Psi)']'              = rho Z' - Z'^2/2

First integral of the first equation: Z' = rho + G/(2 Psi), G = F/pi - rho^2.
Substituting into the second:

  (rho Psi')' - Psi/rho = rho^2/2 - G^2/(8 Psi^2)            (*)

Formulation used here
---------------------
Independent variable t = rho^(1/3) (rho = t^3).  Near the point force the
regular solution is  Psi = a t [1 + c1 t^4 + O(t^6)],  a^3 = 9 F^2/(64 pi^2)
(Foppl core, sigma_rr ~ rho^(-2/3)); the linearised operator about a t has
exponents rho^(1/3 +- 4/3), so the only free local mode is c1 t^4 and the
excluded mode is rho^(-1) (the one violating  rho Psi' - nu Psi -> 0).
Unknowns y = [Psi, u = rho dPsi/drho, Z]:

  dPsi/dt = 3 u / t
  du/dt   = 3 Psi/t + 1.5 t^8 - 3 t^2 G^2/(8 Psi^2)
  dZ/dt   = 3 t^5 + 3 t^2 G/(2 Psi)

BCs: at t0 (small):  Psi = a t0  (relative error O(t0^4) in the core mode,
whose influence on the far solution is ~ t0^14: negligible),
                     Z = -Delta + 3F/(4 pi a) t0^2   (error O(t0^6))
     at t_inf = rho_inf^(1/3):  Z = 0,  Psi = rho/2 - F/(2 pi rho)  (the exact
     far solution; deviations decay like exp(-sqrt(2) rho)).
F is the unknown parameter.  Alternative BC (--literal-nu): u - nu Psi = 0 at
t0 (the paper's BC imposed literally at finite rho0) to show nu-independence.

Usage:  python3 bench/ref_axisym.py            (prints all reference numbers)
"""
import argparse
import json
import sys

import numpy as np
from scipy.integrate import solve_bvp
from scipy.optimize import brentq

PI = np.pi


def a_of_F(F):
    return (9.0 * F * F / (64.0 * PI * PI)) ** (1.0 / 3.0)


class Axisym:
    def __init__(self, t0=1e-3, rho_inf=30.0, tol=1e-8, nu=None, max_nodes=200000):
        self.t0 = t0
        self.tinf = rho_inf ** (1.0 / 3.0)
        self.tol = tol
        self.nu = nu  # None: asymptotic BC Psi = a t0; else literal u - nu Psi = 0
        self.max_nodes = max_nodes
        self.sol = None
        self.F = None
        self.Delta = None

    @staticmethod
    def rhs(t, y, p):
        F = p[0]
        Psi, u, Z = y
        G = F / PI - t ** 6
        dPsi = 3.0 * u / t
        du = 3.0 * Psi / t + 1.5 * t ** 8 - 3.0 * t * t * G * G / (8.0 * Psi * Psi)
        dZ = 3.0 * t ** 5 + 3.0 * t * t * G / (2.0 * Psi)
        return np.vstack([dPsi, du, dZ])

    def bc(self, ya, yb, p):
        F = p[0]
        a = a_of_F(abs(F))
        t0 = self.t0
        rb = self.tinf ** 3
        if self.nu is None:
            c1 = ya[0] - a * t0
        else:
            c1 = ya[1] - self.nu * ya[0]
        return np.array([
            c1,
            ya[2] - (-self.Delta + 3.0 * F / (4.0 * PI * a) * t0 ** 2),
            yb[2],
            yb[0] - (rb / 2.0 - F / (2.0 * PI * rb)),
        ])

    def initial(self, Delta, F):
        t = np.concatenate([np.geomspace(self.t0, 0.3, 40, endpoint=False),
                            np.linspace(0.3, self.tinf, 200)])
        rho = t ** 3
        a = a_of_F(F)
        w = np.exp(-rho)
        Psi = a * t * w + (rho / 2 + 0.2) * (1 - w)
        u = a * t / 3 * w + rho / 2 * (1 - w)
        Z = -Delta * np.exp(-rho)
        return t, np.vstack([Psi, u, Z])

    def solve(self, Delta, guess=None, F_guess=None):
        self.Delta = Delta
        if guess is None:
            F0 = F_guess if F_guess is not None else 1.0
            t, y = self.initial(Delta, F0)
            p = [F0]
        else:
            sol_prev, F_prev = guess
            # resample on a fresh mesh (solve_bvp never removes nodes) and
            # rescale Z to the new Delta
            t, _ = self.initial(Delta, F_prev)
            t = np.unique(np.concatenate([t, sol_prev.x[::max(1, sol_prev.x.size // 400)]]))
            y = sol_prev.sol(t)
            D_prev = -sol_prev.y[2, 0]
            y[2] *= Delta / D_prev
            p = [F_prev * Delta / D_prev]
        res = solve_bvp(self.rhs, self.bc, t, y, p=p, tol=self.tol,
                        max_nodes=self.max_nodes, bc_tol=self.tol)
        if res.status != 0:
            raise RuntimeError(f"solve_bvp failed at Delta={Delta}: {res.message}")
        self.sol = res
        self.F = res.p[0]
        return res

    # --- derived quantities -------------------------------------------------
    def state(self, rho):
        t = np.asarray(rho) ** (1.0 / 3.0)
        return self.sol.sol(t)

    def sigma_tt(self, rho):
        Psi, u, Z = self.state(rho)
        return u / rho

    def dsigma_tt(self, rho):
        """d(sigma_thth)/drho using the ODE for du/drho (exact given state)."""
        Psi, u, Z = self.state(rho)
        G = self.F / PI - rho ** 2
        du_drho = Psi / rho + rho ** 2 / 2 - G * G / (8 * Psi * Psi)
        return (du_drho * rho - u) / rho ** 2

    def min_sigma_tt(self):
        rho = np.linspace(0.05, min(self.tinf ** 3, 12.0), 4000)
        d = self.dsigma_tt(rho)
        s = self.sigma_tt(rho)
        i = np.argmin(s)
        # bracket derivative sign change around i
        lo, hi = rho[max(i - 1, 0)], rho[min(i + 1, len(rho) - 1)]
        if self.dsigma_tt(lo) * self.dsigma_tt(hi) > 0:
            raise RuntimeError("minimum not bracketed")
        rstar = brentq(self.dsigma_tt, lo, hi, xtol=1e-15, rtol=1e-15)
        return rstar, float(self.sigma_tt(rstar))

    def compressive_annulus(self):
        rho = np.linspace(0.02, min(self.tinf ** 3, 20.0), 20000)
        s = self.sigma_tt(rho)
        idx = np.where(np.sign(s[:-1]) != np.sign(s[1:]))[0]
        roots = [brentq(self.sigma_tt, rho[i], rho[i + 1], xtol=1e-15, rtol=1e-15) for i in idx]
        return roots


def solve_at(model, Delta, start=None, coarse_tol=1e-6):
    """Continuation (coarse tolerance, adaptive step) from Delta=0.5, or from a
    given (Delta, sol, F), to Delta; then a final solve at model.tol."""
    tol_final = model.tol
    model.tol = max(coarse_tol, tol_final)
    try:
        if start is None:
            Dcur = 0.5
            model.solve(Dcur, F_guess=0.46)
        else:
            Dcur, sol, F = start
            model.sol, model.F = sol, F
        fac = 1.15
        while Dcur != Delta:
            f = fac if Delta > Dcur else 1 / fac
            Dn = min(Delta, Dcur * f) if Delta > Dcur else max(Delta, Dcur * f)
            saved = (model.sol, model.F)
            try:
                model.solve(Dn, guess=saved)
                Dcur = Dn
                fac = min(1.15, fac ** 1.5)
            except RuntimeError:
                model.sol, model.F = saved
                fac = fac ** 0.5
                if fac < 1.0005:
                    raise
    finally:
        model.tol = tol_final
    model.solve(Delta, guess=(model.sol, model.F))
    return model.F


def onset(model):
    """Delta_c where min sigma_thth = 0; returns (Delta_c, rho_c, F_c)."""
    cache = {}

    def g(D):
        solve_at(model, D, start=cache.get("last"))
        cache["last"] = (D, model.sol, model.F)
        r, s = model.min_sigma_tt()
        cache[D] = (r, s, model.F)
        return s

    Dc = brentq(g, 2.3, 2.8, xtol=1e-13, rtol=1e-14)
    g(Dc)
    r, s, F = cache[Dc]
    return Dc, r, F, s


def run_all(t0, rho_inf, tol, nu=None):
    res = {"t0": t0, "rho_inf": rho_inf, "tol": tol, "nu_literal": nu}
    m = Axisym(t0=t0, rho_inf=rho_inf, tol=tol, nu=nu)
    Fs = {}
    last = None
    for D in [1, 2, 4, 10, 20]:
        F = solve_at(m, float(D), start=last)
        last = (float(D), m.sol, m.F)
        Fs[D] = F
        if D in (4, 10):
            res[f"annulus_{D}"] = m.compressive_annulus()
            res[f"min_sigma_tt_{D}"] = m.min_sigma_tt()
        res[f"nodes_{D}"] = m.sol.x.size
    res["F"] = Fs
    m2 = Axisym(t0=t0, rho_inf=rho_inf, tol=tol, nu=nu)
    Dc, rc, Fc, s = onset(m2)
    res.update({"Delta_c": Dc, "rho_c": rc, "F_c": Fc, "min_sigma_at_c": s})
    return res


# --- independent cross-check: Psi-only BVP in s = ln rho, Delta by quadrature
def delta_of_F_logform(F, rho0=1e-9, rho_inf=30.0, tol=1e-8):
    """Given F, solve (*) for Psi = rho^(1/3) P(s), rho Psi' = rho^(1/3) U(s),
    s = ln rho, with P(s0) = a, Psi(rho_inf) = rho/2 - F/(2 pi rho); then
    Delta = -Z(0) = -int_0^inf Z' drho  (Z' = rho + G/(2 Psi)) by quadrature.
    Returns (Delta, sol)."""
    from scipy.integrate import quad
    a = a_of_F(F)
    s0, s1 = np.log(rho0), np.log(rho_inf)

    def rhs(s, y):
        P, U = y
        rho = np.exp(s)
        G = F / PI - rho ** 2
        return np.vstack([U - P / 3, P - U / 3 + rho ** (8 / 3) / 2 - G * G / (8 * P * P)])

    def bc(ya, yb):
        rb = rho_inf
        return np.array([ya[0] - a, yb[0] - (rb / 2 - F / (2 * PI * rb)) / rb ** (1 / 3)])

    s = np.linspace(s0, s1, 400)
    rho = np.exp(s)
    w = np.exp(-rho)
    P = a * w + (rho / 2 + 0.2) / rho ** (1 / 3) * (1 - w)
    U = a / 3 * w + (rho / 2) / rho ** (1 / 3) * (1 - w)
    res = solve_bvp(rhs, bc, s, np.vstack([P, U]), tol=tol, max_nodes=200000, bc_tol=tol)
    if res.status != 0:
        raise RuntimeError(res.message)

    def dZds(s):
        rho = np.exp(s)
        P = res.sol(s)[0]
        Psi = rho ** (1 / 3) * P
        return rho * (rho + (F / PI - rho ** 2) / (2 * Psi))

    brk = list(np.linspace(s0, s1, 60))
    tot = 0.0
    for lo, hi in zip(brk[:-1], brk[1:]):
        tot += quad(dZds, lo, hi, epsabs=1e-14, epsrel=1e-13, limit=200)[0]
    core = 3 * F / (4 * PI * a) * rho0 ** (2 / 3)
    return tot + core, res


def F_of_delta_logform(Delta, F_lo, F_hi, **kw):
    return brentq(lambda F: delta_of_F_logform(F, **kw)[0] - Delta, F_lo, F_hi,
                  xtol=1e-13, rtol=1e-14)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--t0", type=float, default=1e-3)
    ap.add_argument("--rho-inf", type=float, default=30.0)
    ap.add_argument("--tol", type=float, default=1e-8)
    ap.add_argument("--literal-nu", type=float, default=None)
    ap.add_argument("--study", action="store_true", help="convergence study")
    ap.add_argument("--profile", action="store_true",
                    help="Psi, sigma_thth, Z at a few radii for Delta = 1, 4, 10")
    ap.add_argument("--crosscheck", action="store_true",
                    help="independent ln(rho) Psi-only formulation for F(Delta)")
    args = ap.parse_args()
    if args.profile:
        m = Axisym(t0=args.t0, rho_inf=args.rho_inf, tol=args.tol)
        last = None
        for D in [1.0, 4.0, 10.0]:
            solve_at(m, D, start=last)
            last = (D, m.sol, m.F)
            for rho in [0.1, 0.5, 1.0, 2.0, 4.0]:
                Psi, u, Z = m.state(rho)
                print(json.dumps({"Delta": D, "F": m.F, "rho": rho, "Psi": float(Psi),
                                  "sigma_rr": float(Psi / rho), "sigma_tt": float(u / rho),
                                  "Z": float(Z)}), flush=True)
    elif args.crosscheck:
        for D, (lo, hi) in {1: (0.9, 1.3), 2: (2.4, 2.9), 4: (6.0, 6.8), 10: (19, 21), 20: (44, 47)}.items():
            F = F_of_delta_logform(float(D), lo, hi, tol=args.tol)
            print(json.dumps({"Delta": D, "F_logform": F}), flush=True)
    elif not args.study:
        r = run_all(args.t0, args.rho_inf, args.tol, args.literal_nu)
        print(json.dumps(r, default=float))
    else:
        for (t0, ri, tol, nu) in [(1e-3, 30, 1e-8, None), (1e-3, 30, 1e-9, None),
                                  (1e-2, 30, 1e-8, None), (1e-4, 30, 1e-8, None),
                                  (1e-3, 20, 1e-8, None), (1e-3, 45, 1e-8, None),
                                  (1e-2, 30, 1e-8, 0.3), (1e-2, 30, 1e-8, 0.0),
                                  (1e-3, 30, 1e-8, 0.3), (1e-3, 30, 1e-8, 0.0)]:
            r = run_all(t0, ri, tol, nu)
            print(json.dumps(r, default=float), flush=True)
