#!/usr/bin/env python3
"""Independent check of the linear indentation stiffness of a pressurized shell
with bending (Vella et al. 2015 SI eq. fvk1:p>0 linearised about Z = 0,
Psi = rho/2):

    tau^-2 lap^2 Z - (1/2) lap Z + Z = -(F/2pi) delta(rho)/rho,   Z -> 0 at inf.

(F/2pi) delta(rho)/rho is F times the 2-D Dirac delta, so with the Hankel
transform Zhat(k) = 2 pi int Z J0(k rho) rho drho:
    (k^4/tau^2 + k^2/2 + 1) Zhat = -F,
    Delta = -Z(0) = (F/2pi) I(tau),  I(tau) = int_0^inf k dk / (k^4/tau^2 + k^2/2 + 1).
With q = k^2 and s = sqrt(1 - 16/tau^2) the roots of q^2/tau^2 + q/2 + 1 are
q = -(tau^2/4)(1 -+ s), and I = 2 artanh(s)/s, so
    F/Delta = pi s / artanh(s)                         (tau > 4)
    F/Delta = pi s' / arctan(s'),  s' = sqrt(16/tau^2 - 1)   (tau < 4)
    F/Delta = pi                                        (tau = 4)
(tau -> 0: F/Delta -> 8/tau, the plate-on-foundation limit; tau -> inf:
F/Delta ~ pi / ln(tau/2) -> 0 logarithmically, the membrane limit.)

Two independent numerical evaluations of I(tau) (neither uses the closed form):
  (1) scipy.integrate.quad of the k-integral on [0, inf), split at k = tau/2;
  (2) I = (1/2) int_0^inf dq/(q^2/tau^2 + q/2 + 1) with q = e^x, composite
      20-point Gauss-Legendre on x in [-60, 60 + 2 ln(tau+1)], 4000 panels.
"""
import json

import numpy as np
from scipy.integrate import quad


def formula(tau):
    if tau > 4:
        s = np.sqrt(1 - 16 / tau ** 2)
        return np.pi * s / np.arctanh(s)
    if tau < 4:
        s = np.sqrt(16 / tau ** 2 - 1)
        return np.pi * s / np.arctan(s)
    return np.pi


def I_quad(tau):
    f = lambda k: k / (k ** 4 / tau ** 2 + k ** 2 / 2 + 1)
    # split at the scale of the roots so quad resolves both
    kc = max(tau / 2, 1.0)
    a = quad(f, 0, kc, epsabs=0, epsrel=1e-13, limit=500)[0]
    b = quad(f, kc, np.inf, epsabs=0, epsrel=1e-13, limit=500)[0]
    return a + b


def I_gauss(tau, n=4000):
    """I = (1/2) int_0^inf dq / (q^2/tau^2 + q/2 + 1); substitute q = e^x and
    integrate over x in [-60, 60] with composite Gauss-Legendre."""
    xg, wg = np.polynomial.legendre.leggauss(20)
    edges = np.linspace(-60, 60 + 2 * np.log(tau + 1), n + 1)
    tot = 0.0
    for lo, hi in zip(edges[:-1], edges[1:]):
        x = 0.5 * (hi - lo) * xg + 0.5 * (hi + lo)
        q = np.exp(x)
        tot += 0.5 * (hi - lo) * np.sum(wg * q / (q * q / tau ** 2 + q / 2 + 1))
    return 0.5 * tot


if __name__ == "__main__":
    for tau in [2.0, 4.0, 5.0, 10.0, 52.5, 378.0]:
        k1 = 2 * np.pi / I_quad(tau)
        k2 = 2 * np.pi / I_gauss(tau)
        kf = formula(tau)
        print(json.dumps({"tau": tau, "F_over_Delta_formula": kf,
                          "F_over_Delta_quad": k1, "F_over_Delta_gauss": k2,
                          "relerr_quad": abs(k1 / kf - 1), "relerr_gauss": abs(k2 / kf - 1)}))
