#!/usr/bin/env python3
"""Independent references for the axisymmetric membrane shell at large depth (issue 11,
item 5: the membrane model to Δ = 10⁴, through mirror buckling).

    python3 bench/ref_axisym_large.py [--tol 1e-8] > bench/ref_axisym_large.jsonl

The formulation of bench/ref_axisym.py (first integral, t = ρ^{1/3}, unknowns
[Ψ, ρΨ', Z], Föppl core cut at t0 = 1e-3, Z = 0 and the exact far field Ψ = ρ/2 − F/(2πρ)
at ρ_∞), with one change: ρ_∞ = 2√Δ_max + 24 for every depth (the ridge of the inverted
cap sits near ρ = √Δ, and the deflection decays like exp(−√2 ρ) beyond it), so that one
mesh variable serves the whole continuation. Continuation in Δ from 0.5 at tol 1e-6 with
steps of at most a factor 1.15 (halved in ln after a failure), then each target depth solved
again at --tol from its coarse solution. One JSON line per target: Δ, F, F/Δ, nodes,
and the same solve at 10 × tol (the change is printed as `dF_tol`).

The committed bench/ref_axisym_large.jsonl holds Δ = 100, 300, 1000 (about 25 min of one
core under load; the run was stopped on its way to Δ = 3000). F at 10 × tol changes by
≤ 6e-12 relative.
"""
import argparse
import json
import math
import sys
import os

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ref_axisym import Axisym  # noqa: E402

TARGETS = [100.0, 300.0, 1000.0, 3000.0, 10000.0]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tol", type=float, default=1e-8)
    ap.add_argument("--max", type=float, default=max(TARGETS))
    args = ap.parse_args()
    rho_inf = 2.0 * math.sqrt(args.max) + 24.0
    m = Axisym(rho_inf=rho_inf, tol=1e-6, max_nodes=400000)
    m.solve(0.5, F_guess=0.46)
    d = 0.5
    fac = 1.15
    for target in [t for t in TARGETS if t <= args.max]:
        while d < target:
            dn = min(target, d * fac)
            saved = (m.sol, m.F)
            try:
                m.solve(dn, guess=saved)
                d = dn
                fac = min(1.15, fac ** 1.5)
            except RuntimeError:
                m.sol, m.F = saved
                fac = fac ** 0.5
                if fac < 1.0005:
                    raise
        coarse = (m.sol, m.F)
        out = {"delta": target, "rho_inf": rho_inf}
        for key, tol in [("F_loose", 10 * args.tol), ("F", args.tol)]:
            m.tol = tol
            m.solve(target, guess=coarse)
            out[key] = float(m.F)
            out["nodes"] = int(m.sol.x.size)
        m.tol = 1e-6
        m.sol, m.F = coarse
        m.Delta = target
        out["F_over_delta"] = out["F"] / target
        out["dF_tol"] = out["F_loose"] / out["F"] - 1.0
        out["tol"] = args.tol
        print(json.dumps(out), flush=True)


if __name__ == "__main__":
    main()
