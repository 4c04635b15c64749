#!/usr/bin/env python3
"""Independent references for the axisymmetric membrane shell at large depth (issue 11,
item 5: the membrane model to Δ = 10⁴, through mirror buckling).

    python3 bench/ref_axisym_large.py [--tol 1e-8] > bench/ref_axisym_large.jsonl

The formulation of bench/ref_axisym.py (first integral, t = ρ^{1/3}, unknowns
[Ψ, ρΨ', Z], Föppl core cut at t0 = 1e-3, Z = 0 and the exact far field Ψ = ρ/2 − F/(2πρ)
at ρ_∞), with one change: ρ_∞ = 2√Δ_max + 24 for every depth (the ridge of the inverted
cap sits near ρ = √Δ, and the deflection decays like exp(−√2 ρ) beyond it), so that one
mesh variable serves the whole continuation. Continuation in Δ from 0.5 at tol 1e-6
(step halved in ln after a failure), then each target depth solved again at --tol from its
coarse solution. One JSON line per target: Δ, F, F/Δ, nodes, and F at 10 × tol (the change
is printed as `dF_tol`).

Continuation (since session 4): each depth from the last by the mirror-buckling similarity
(`similarity_guess`: the ridge moves with F/π instead of being smeared over the old and new
places), steps ≤ 1.25, on a fresh mesh fine across the predicted ridge; each target then
tightened 1e-6 → --tol in steps of about 2 on its own mesh. One JSON line per target also
gives the compressive annulus (the zeros of σ_θθ). The committed file:

    python3 bench/ref_axisym_large.py --tol 1e-8 --targets 100,300,1000,3000
    python3 bench/ref_axisym_large.py --tol 5e-8 --targets 10000

(1e-8 fails at Δ = 10⁴: solve_bvp's mesh collapses; F changes by 8.6e-13 from tol 1e-7 to
5e-8 there). About 6 s of CPU in all (45 s wall at load 17).
"""
import argparse
import json
import math
import sys
import os

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ref_axisym import Axisym  # noqa: E402
import numpy as np  # noqa: E402
from scipy.integrate import solve_bvp  # noqa: E402

TARGETS = [100.0, 300.0, 1000.0, 3000.0, 10000.0]


def similarity_guess(model, sol_prev, F_prev, D_prev, Delta):
    """The previous solution mapped to depth Delta by the mirror-buckling similarity
    (derived in crates/theory/src/membrane/guesses.rs): with eta = rho^2 and Phi = rho Psi, the
    inverted cap Phi = (F/pi - eta)/2, Z = eta - F/pi, the far field Phi = (eta - F/pi)/2, Z = 0,
    and the first integral dZ/deta = 1/2 + (F/pi - eta)/(4 Phi) are invariant under
    eta -> k eta, Phi -> k Phi, Z -> k Z, F -> k F (k = Delta/D_prev); only the
    compatibility equation's Phi'' (the ridge of O(1) width in eta, and the core) is off,
    by a factor 1/k. In (t = rho^{1/3}; Psi, u = rho Psi', Z): t -> k^{1/6} t,
    Psi -> k^{1/2} Psi, u -> k^{1/2} u, Z -> k Z. The mesh is fresh (solve_bvp only adds
    nodes), fine across the predicted ridge."""
    k = Delta / D_prev
    s = k ** (1.0 / 6.0)
    # The mesh: a fresh coarse one plus nodes at spacing 1/2 in eta = t^6 across the ridge
    # (|eta - F/pi| < 60), where the width is O(1) in eta at every depth.
    eta_r = F_prev * k / math.pi
    eta = eta_r + np.linspace(-60.0, 60.0, 241)
    t_ridge = eta[eta > model.t0 ** 6] ** (1.0 / 6.0)
    t = np.concatenate([model.initial(Delta, F_prev)[0], t_ridge, [model.tinf]])
    t = np.unique(t[(t >= model.t0) & (t <= model.tinf)])
    t_old = np.clip(t / s, model.t0, model.tinf)
    y = sol_prev.sol(t_old)
    y[0] *= math.sqrt(k)
    y[1] *= math.sqrt(k)
    y[2] *= k
    return t, y, [F_prev * k]


def solve_similar(model, sol_prev, F_prev, D_prev, Delta):
    model.Delta = Delta
    t, y, p = similarity_guess(model, sol_prev, F_prev, D_prev, Delta)
    res = solve_bvp(model.rhs, model.bc, t, y, p=p, tol=model.tol,
                    max_nodes=model.max_nodes, bc_tol=model.tol)
    if res.status != 0:
        raise RuntimeError(f"solve_bvp failed at Delta={Delta}: {res.message}")
    model.sol, model.F = res, res.p[0]
    return res


def compressive_zone(model):
    """The ends of the annulus where σ_θθ = u/ρ < 0: sign changes on a grid geometric in ρ
    and fine (spacing 0.05 in η = ρ²) across the ridge, refined by brentq on the interpolant."""
    from scipy.optimize import brentq
    rb = model.tinf ** 3
    eta_r = model.F / math.pi
    eta = eta_r + np.linspace(-60.0, 60.0, 2401)
    rho = np.unique(np.concatenate([np.geomspace(1e-3, rb * 0.999, 20000),
                                    np.sqrt(eta[eta > 0])]))
    st = model.sigma_tt(rho)
    idx = np.where(np.sign(st[:-1]) != np.sign(st[1:]))[0]
    return [brentq(model.sigma_tt, rho[i], rho[i + 1], xtol=1e-14, rtol=1e-15) for i in idx]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tol", type=float, default=1e-8)
    ap.add_argument("--max", type=float, default=max(TARGETS))
    ap.add_argument("--targets", type=str, default=None,
                    help="comma-separated depths (default: 100,300,1000,3000,10000)")
    ap.add_argument("--step", type=float, default=1.25, help="largest continuation factor")
    args = ap.parse_args()
    targets = TARGETS if args.targets is None else [float(v) for v in args.targets.split(",")]
    targets = [t for t in targets if t <= args.max]
    rho_inf = 2.0 * math.sqrt(args.max) + 24.0
    m = Axisym(rho_inf=rho_inf, tol=1e-6, max_nodes=400000)
    m.solve(0.5, F_guess=0.46)
    d = 0.5
    fac = args.step
    for target in targets:
        while d < target:
            dn = min(target, d * fac)
            saved = (m.sol, m.F)
            try:
                solve_similar(m, m.sol, m.F, d, dn)
                d = dn
                fac = min(args.step, fac ** 1.5)
                print(f"# Delta {d:.6g} F {m.F:.12g} nodes {m.sol.x.size}", file=sys.stderr,
                      flush=True)
            except RuntimeError:
                m.sol, m.F = saved
                fac = fac ** 0.5
                if fac < 1.0005:
                    raise
        coarse = (m.sol, m.F)
        out = {"delta": target, "rho_inf": rho_inf}
        # Tightened in steps of about 2 (1e-6, 5e-7, 2e-7, 1e-7, ...), each from the last
        # solution on its own mesh: a fresh mesh at tol 1e-8 makes solve_bvp refine from
        # unconverged iterates at Δ = 10⁴, and even this ladder fails below 5e-8 there
        # (the mesh collapses to h ~ 1e-11 at η ≈ F/π + 95: run Δ = 10⁴ with --tol 5e-8).
        ladder = [c * 10.0 ** e for e in range(-6, -13, -1) for c in (1.0, 0.5, 0.2)]
        ladder = [v for v in ladder if v >= args.tol * (1 - 1e-9)]
        for tol in ladder:
            m.tol = tol
            res = solve_bvp(m.rhs, m.bc, m.sol.x, m.sol.y, p=[m.F], tol=tol,
                            max_nodes=m.max_nodes, bc_tol=tol)
            if res.status != 0:
                raise RuntimeError(f"solve_bvp failed at Delta={target}, tol {tol}: "
                                   f"{res.message} ({res.x.size} nodes)")
            m.sol, m.F = res, res.p[0]
            if abs(tol / (10 * args.tol) - 1) < 1e-9:
                out["F_loose"] = float(m.F)
            out["F"] = float(m.F)
            out["nodes"] = int(m.sol.x.size)
        out["compressive_zone"] = compressive_zone(m)
        m.tol = 1e-6
        m.sol, m.F = coarse
        m.Delta = target
        out["F_over_delta"] = out["F"] / target
        out["dF_tol"] = out["F_loose"] / out["F"] - 1.0
        out["tol"] = args.tol
        print(json.dumps(out), flush=True)


if __name__ == "__main__":
    main()
