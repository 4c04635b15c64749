#!/usr/bin/env python3
"""Tension-field (FT, wrinkled) membrane model of an indented pressurized shell
(Vella et al. 2015, main text eqs. FTzeta-FTclosure; SI "The wrinkled region",
"Matching boundary conditions", "The final condition"), solved with scipy.

Dimensionless variables as in the SI (rho = r/l_p, Z = R zeta/l_p^2, Psi with
sigma_rr = Psi/rho, sigma_thth = Psi', F = f/(p l_p^2), Delta = delta R/l_p^2).

Regions
  inner tensile 0 < rho < L_I and outer tensile rho > L_O: membrane equations.
  Vertical force balance integrates once, *globally* (the point force is the
  only source besides the pressure):  Psi (rho - Z') = rho^2/2 - F/(2 pi), i.e.
      Z' = rho + (F/pi - rho^2) / (2 Psi),                      (1)
  and compatibility becomes
      (rho Psi')' - Psi/rho = rho^2/2 - (F/pi - rho^2)^2/(8 Psi^2).   (2)
  wrinkled L_I < rho < L_O: sigma_thth = 0 => Psi = C, and (1) holds with
  Psi = C (equivalent to Z'' = 1 - rho/C, eq. WrinkledFB), so Z is a cubic.

Closure (derived here from the strain relations, dimensionless with strains
scaled by l_p^2/R^2 and u_r = l_p (l_p^2/R^2) U):
  eps_rr:    U' + Z'^2/2 + Z = Psi/rho - nu Psi'
  eps_thth:  U/rho + Z       = Psi' - nu Psi/rho     (tensile regions only;
             in the wrinkled zone the excess hoop length goes into wrinkles)
  Tensile side of each edge (Psi = C, Psi' = 0): U = -nu C - rho Z.
  Wrinkled zone: U' = C/rho - Z'^2/2 - Z.  Continuity of U at both edges:
      L_I Z(L_I) - L_O Z(L_O) = int_{L_I}^{L_O} (C/rho - Z'^2/2 - Z) drho,
  and integrating Z by parts:
      C ln(L_O/L_I) = int_{L_I}^{L_O} (Z'^2/2 - rho Z') drho           (3)
  (nu drops out). With (1), Z'^2/2 - rho Z' = (F/pi - rho^2)^2/(8C^2) - rho^2/2,
  integrated in closed form.

Numerical formulation: solve_bvp on xi in [xi0, 1] with 6 components and 4
parameters p = [F, C, L_I, L_O]:
  inner (rho = L_I xi^3, Foppl core smooth in xi): [Psi_i, u_i = rho Psi_i', Z_i]
  outer (rho = L_O + X (xi - xi0)/(1 - xi0)):      [Psi_o, v_o = Psi_o', Z_o]
BCs (10): core Psi_i = a rho0^(1/3), a^3 = 9F^2/(64 pi^2); Z_i = -Delta +
3F/(4 pi a) rho0^(2/3); Psi_i(L_I) = C, u_i(L_I) = 0; Psi_o(L_O) = C,
v_o(L_O) = 0; Z_o(L_O) = Z_i(L_I) + int_{L_I}^{L_O} (1) with Psi = C;
Psi_o(L_O + X) = rho/2 - F/(2 pi rho); Z_o(L_O + X) = 0; and (3).
"""
import argparse
import json
import sys

import numpy as np
from scipy.integrate import solve_bvp

PI = np.pi


def a_of_F(F):
    return (9.0 * F * F / (64.0 * PI * PI)) ** (1.0 / 3.0)


class FT:
    def __init__(self, xi0=1e-3, X=25.0, tol=1e-8, max_nodes=40000):
        self.xi0, self.X, self.tol, self.max_nodes = xi0, X, tol, max_nodes
        self.Delta = None
        self.sol = None

    def rho_in(self, xi, LI):
        return LI * xi ** 3

    def rho_out(self, xi, LO):
        return LO + self.X * (xi - self.xi0) / (1 - self.xi0)

    def rhs(self, xi, y, p):
        F, C, LI, LO = p
        Pi, ui, Zi, Po, vo, Zo = y
        # inner
        rho = LI * xi ** 3
        drho = 3 * LI * xi ** 2
        G = F / PI - rho ** 2
        dPi = 3 * ui / xi
        dui = (Pi / rho + rho ** 2 / 2 - G * G / (8 * Pi * Pi)) * drho
        dZi = (rho + G / (2 * Pi)) * drho
        # outer
        r = self.rho_out(xi, LO)
        h = self.X / (1 - self.xi0)
        Go = F / PI - r ** 2
        rhs2 = r ** 2 / 2 - Go * Go / (8 * Po * Po)
        dPo = vo * h
        dvo = (rhs2 + Po / r - vo) / r * h
        dZo = (r + Go / (2 * Po)) * h
        return np.vstack([dPi, dui, dZi, dPo, dvo, dZo])

    @staticmethod
    def wrinkled_integrals(F, C, LI, LO):
        f = F / PI
        # int (1) with Psi = C
        dZ = (LO ** 2 - LI ** 2) / 2 + (f * (LO - LI) - (LO ** 3 - LI ** 3) / 3) / (2 * C)

        def prim(r):
            return (f * f * r - 2 * f * r ** 3 / 3 + r ** 5 / 5) / (8 * C * C) - r ** 3 / 6
        return dZ, prim(LO) - prim(LI)

    def bc(self, ya, yb, p):
        F, C, LI, LO = p
        a = a_of_F(abs(F))
        rho0 = LI * self.xi0 ** 3
        rb = LO + self.X
        dZ, I = self.wrinkled_integrals(F, C, LI, LO)
        return np.array([
            ya[0] - a * rho0 ** (1 / 3),
            ya[2] - (-self.Delta + 3 * F / (4 * PI * a) * rho0 ** (2 / 3)),
            yb[0] - C,
            yb[1],
            ya[3] - C,
            ya[4],
            ya[5] - (yb[2] + dZ),
            yb[3] - (rb / 2 - F / (2 * PI * rb)),
            yb[5],
            C * np.log(LO / LI) - I,
        ])

    def guess(self, Delta, F, C, LI, LO, ZI=None, ZO=None):
        xi = np.concatenate([np.geomspace(self.xi0, 0.2, 30, endpoint=False), np.linspace(0.2, 1, 300)])
        if ZI is None:
            ZI = -0.6 * Delta
        dZ, _ = self.wrinkled_integrals(F, C, LI, LO)
        ZO = ZI + dZ if ZO is None else ZO
        Pi = C * xi
        ui = C * xi / 3 * (1 - xi ** 4)
        Zi = -Delta + (ZI + Delta) * xi ** 2
        r = self.rho_out(xi, LO)
        P0 = r / 2 - F / (2 * PI * r)
        P0L = LO / 2 - F / (2 * PI * LO)
        e = np.exp(-(r - LO))
        Po = P0 + (C - P0L) * e * (1 + (r - LO))  # zero slope mismatch at LO approx
        vo = np.gradient(Po, r)
        vo[0] = 0
        Zo = ZO * e * (1 + (r - LO))
        return xi, np.vstack([Pi, ui, Zi, Po, vo, Zo]), [F, C, LI, LO]

    def solve(self, Delta, xi, y, p, tol=None):
        self.Delta = Delta
        res = solve_bvp(self.rhs, self.bc, xi, y, p=p, tol=tol or self.tol,
                        bc_tol=tol or self.tol, max_nodes=self.max_nodes)
        if res.status != 0:
            raise RuntimeError(f"Delta={Delta}: {res.message}")
        self.sol = res
        return res

    def result(self):
        F, C, LI, LO = self.sol.p
        return dict(Delta=self.Delta, F=F, C=C, L_I=LI, L_O=LO, nodes=int(self.sol.x.size))

    def check_tension(self):
        """min sigma_thth in the tensile regions (must be >= 0 for consistency)."""
        F, C, LI, LO = self.sol.p
        xi = np.linspace(self.xi0, 1, 20001)
        y = self.sol.sol(xi)
        rho_i = LI * xi ** 3
        return float(np.min(y[1] / rho_i)), float(np.min(y[4]))


def resample(m, sol):
    xi = np.unique(np.concatenate([np.geomspace(m.xi0, 0.2, 30, endpoint=False),
                                   np.linspace(0.2, 1, 300), sol.x[::max(1, sol.x.size // 500)]]))
    return xi, sol.sol(xi)


def march(m, targets, D0=3.0, coarse=1e-6, log=None):
    """Continuation in log(Delta) from D0 using an initial guess built from the
    axisymmetric solution's data at D0."""
    xi, y, p = m.guess(D0, F=4.46, C=0.376, LI=0.46, LO=0.88, ZI=-1.87, ZO=-1.05)
    m.solve(D0, xi, y, p, tol=coarse)
    out = {}
    D = D0
    fac = 1.2
    for T in sorted(targets):
        while D < T:
            Dn = min(T, D * fac)
            sol = m.sol
            xi, y = resample(m, sol)
            Fp, Cp, LIp, LOp = sol.p
            s = Dn / D
            # scale guess using large-Delta scalings (F ~ D, C ~ D^1/2, L_O ~ D^1/2, L_I ~ D^-1/2)
            pg = [Fp * s, Cp * s ** 0.5, LIp * s ** -0.5, LOp * s ** 0.5]
            y = y.copy()
            y[2] *= s
            y[5] *= s
            try:
                m.solve(Dn, xi, y, pg, tol=coarse)
            except RuntimeError:
                try:
                    m.solve(Dn, xi, resample(m, sol)[1], list(sol.p), tol=coarse)
                except RuntimeError:
                    m.sol = sol
                    fac = fac ** 0.5
                    if fac < 1.001:
                        raise
                    continue
            D = Dn
            fac = min(1.2, fac ** 1.5)
        # refine at target
        coarse_sol = m.sol
        tol_used = None
        for tol in [m.tol, 3 * m.tol, 10 * m.tol, 100 * m.tol]:
            xi, y = resample(m, coarse_sol)
            try:
                m.solve(T, xi, y, list(coarse_sol.p), tol=tol)
                tol_used = tol
                break
            except RuntimeError:
                continue
        if tol_used is None:
            raise RuntimeError(f"refinement failed at Delta={T}")
        r = {k: (float(v) if not isinstance(v, int) else v) for k, v in m.result().items()}
        r["tol_used"] = tol_used
        r["min_sigma_tt_inner"], r["min_sigma_tt_outer"] = m.check_tension()
        out[T] = r
        if log:
            print(json.dumps(r), file=log, flush=True)
        m.sol = coarse_sol
        m.Delta = T
    return out


def inner_f():
    """SI inner tensile problem: A solves A/(2 sqrt(1+A)) = sqrt(1+A) -
    A^(-1/2) asinh(A^(1/2)); for A < 0 the last term is arcsin(sqrt(-A))/sqrt(-A).
    f = (1+A)^(-1/2).  (Paper: A ~ -0.696529, f ~ 1.81527.)"""
    from scipy.optimize import brentq

    def g(A):
        b = np.sqrt(-A)
        return A / (2 * np.sqrt(1 + A)) - np.sqrt(1 + A) + np.arcsin(b) / b
    A = brentq(g, -0.9, -0.5, xtol=1e-16, rtol=1e-15)
    return A, 1 / np.sqrt(1 + A)


def leading_closure_residual(lamO):
    """int_0^lamO (w'^2/2 - xi w') dxi for the leading-order wrinkled profile
    w = -1 + B xi + xi^2/2 - xi^3/(6 mu), mu = 2 lamO^3/(3(2+lamO^2)),
    B = F/(2 pi mu Delta) with F/(2 pi Delta) = lamO (lamO - 2 mu)/2."""
    from scipy.integrate import quad
    mu = 2 * lamO ** 3 / (3 * (2 + lamO ** 2))
    B = lamO * (lamO - 2 * mu) / 2 / mu
    wp = lambda x: B + x - x * x / (2 * mu)
    return quad(lambda x: wp(x) ** 2 / 2 - x * wp(x), 0, lamO, epsabs=1e-13, epsrel=1e-12)[0]


def asymptotes(D):
    lamO = np.sqrt(6 * (np.sqrt(5) - 2))
    mu = 2 * lamO ** 3 / (3 * (2 + lamO ** 2))
    F_over_D = 2 * PI * lamO * (lamO - 2 * mu) / 2
    # lamI from lamI [F/(2 pi D)]^2 / mu^3 = f^2 (SI eq. lamI)
    A, f = inner_f()
    lamI = f ** 2 * mu ** 3 / (F_over_D / (2 * PI)) ** 2
    return dict(L_O=lamO * D ** 0.5, L_I=lamI * D ** -0.5, F=F_over_D * D, C=mu * D ** 0.5,
                lamO=lamO, mu=mu, F_over_D=F_over_D, lamI=lamI, A=A, f=f,
                closure_residual_at_lamO=leading_closure_residual(lamO))


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--xi0", type=float, default=1e-3)
    ap.add_argument("--X", type=float, default=25.0)
    ap.add_argument("--tol", type=float, default=1e-8)
    ap.add_argument("--deltas", type=float, nargs="*", default=[3, 5, 10, 100, 1000])
    ap.add_argument("--constants", action="store_true", help="print asymptotic constants")
    ap.add_argument("--onset", action="store_true",
                    help="march down from Delta=3 towards Delta_c (consistency with ref_axisym)")
    ap.add_argument("--near-onset", action="store_true",
                    help="solve at each of --deltas (all in (Delta_c, 3.5]) by continuation from "
                         "Delta = 3 in steps of at most 0.01, down for those below 3 and up for "
                         "those above; one JSON line per depth, in the order of --deltas")
    args = ap.parse_args()
    if args.near_onset:
        m = FT(xi0=args.xi0, X=args.X, tol=args.tol)
        xi, y, p = m.guess(3.0, F=4.46, C=0.376, LI=0.46, LO=0.88, ZI=-1.87, ZO=-1.05)
        m.solve(3.0, xi, y, p, tol=1e-6)
        m.solve(3.0, *resample(m, m.sol), list(m.sol.p))
        start = m.sol
        found = {}
        for side in (sorted([d for d in args.deltas if d < 3.0], reverse=True),
                     sorted([d for d in args.deltas if d >= 3.0])):
            m.sol, m.Delta = start, 3.0
            for T in side:
                while m.Delta != T:
                    D = m.Delta
                    Dn = T if abs(T - D) <= 0.01 else D + 0.01 * np.sign(T - D)
                    sol = m.sol
                    xi, y = resample(m, sol)
                    y[2] *= Dn / D
                    y[5] *= Dn / D
                    m.solve(Dn, xi, y, list(sol.p))
                r = {k: (float(v) if not isinstance(v, int) else v) for k, v in m.result().items()}
                r["width"] = r["L_O"] - r["L_I"]
                r["min_sigma_tt_inner"], r["min_sigma_tt_outer"] = m.check_tension()
                r.update({"xi0": args.xi0, "X": args.X, "tol": args.tol})
                found[T] = r
        for d in args.deltas:
            print(json.dumps(found[d]), flush=True)
        sys.exit(0)
    if args.constants:
        print(json.dumps({k: float(v) for k, v in asymptotes(1.0).items()}))
        sys.exit(0)
    m = FT(xi0=args.xi0, X=args.X, tol=args.tol)
    if args.onset:
        xi, y, p = m.guess(3.0, F=4.46, C=0.376, LI=0.46, LO=0.88, ZI=-1.87, ZO=-1.05)
        m.solve(3.0, xi, y, p, tol=1e-6)
        for D in [2.9, 2.8, 2.7, 2.65, 2.6, 2.58, 2.56, 2.55, 2.54, 2.53, 2.525, 2.522, 2.5205]:
            sol = m.sol
            xi, y = resample(m, sol)
            y[2] *= D / m.Delta
            y[5] *= D / m.Delta
            m.solve(D, xi, y, list(sol.p))
            r = {k: (float(v) if not isinstance(v, int) else v) for k, v in m.result().items()}
            r["width"] = r["L_O"] - r["L_I"]
            print(json.dumps(r), flush=True)
        sys.exit(0)

    class Printer:
        def write(self, line):
            if not line.strip():
                return
            r = json.loads(line)
            a = asymptotes(r["Delta"])
            r.update({k + "_asym": a[k] for k in ("L_O", "L_I", "F", "C")})
            r.update({"xi0": args.xi0, "X": args.X, "tol": args.tol})
            sys.stdout.write(json.dumps(r) + "\n")

        def flush(self):
            sys.stdout.flush()

    march(m, args.deltas, log=Printer())
