#!/usr/bin/env python3
"""The whole sweep jobs as a user runs them, shellindent vs scipy, in one run (bench/sweeps.sh):

    python3 bench/sweeps_compare.py --bin target/release/shellindent [--repeat R] [--tol 1e-8]

shellindent side: the program itself, started as a user starts it (process start, the onset
Δ_c of the tension field by a Brent search, the start from the axisymmetric state and the
continuation all included), `--json` to a pipe:

    shellindent ft     --sweep 2.6:1000:200 --log
    shellindent axisym --sweep 0.05:50:200  --log

at its default tolerance (`--tol` of the program, whose default is chosen so that F is right
to 1e-8 relative; the accuracy is measured here, not assumed).

scipy side: bench/sweeps_scipy.py (the same formulation, guesses and continuation, with
`scipy.integrate.solve_bvp`) on the same 200 depths at tol = bc_tol = TOL (default 1e-8),
timed in this process from the first solve to the last (the interpreter start and the import
of scipy are left out; Δ_c is the reference constant there, not searched): that favours scipy.
The scipy tension field marches at tol 1e-6 and solves each depth again at TOL from its
coarse solution (as bench/ref_ft.py does; marching at 1e-8 itself does not finish in 30 min
with solve_bvp: see TF_MARCH_TOL in bench/sweeps_scipy.py).

The rounds are interleaved (shellindent, scipy, shellindent, ...) so that both sides see the
same load; the medians of the wall times are compared, CPU times (user + system) are printed
beside them.

Accuracy, both sides against the independent references of bench/REFERENCE.md ((B): F at
Δ = 1, 2, 4, 10, 20; (D): F, L_I, L_O at Δ = 3, 5, 10, 100, 1000), each solved the way the
side solves a list of depths (`--delta 1,2,4,10,20` by continuation; scipy's `--reference`
path at TOL); and the largest relative difference of F between the two sweeps over all 200
depths.
"""
import argparse
import json
import math
import os
import resource
import statistics
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy as np  # noqa: E402

import sweeps_scipy as peer  # noqa: E402

JOBS = {
    "tension_field": (["ft", "--sweep", "2.6:1000:200", "--log"], 2.6, 1000.0),
    "axisym": (["axisym", "--sweep", "0.05:50:200", "--log"], 0.05, 50.0),
}
REF_CMD = {
    "axisym": ["axisym", "--delta", ",".join(str(d) for d in peer.REF_AXISYM)],
    "tension_field": ["ft", "--delta", ",".join(str(d) for d in peer.REF_TF)],
}


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run_cli(binary, args, extra):
    c0, t0 = children_cpu(), time.perf_counter()
    out = subprocess.run([binary, *args, *extra, "--json"], capture_output=True, text=True)
    wall, cpu = time.perf_counter() - t0, children_cpu() - c0
    if out.returncode != 0:
        raise SystemExit(f"{' '.join(args)} failed: {out.stderr.strip()}")
    return wall, cpu, json.loads(out.stdout)


def run_scipy(model, deltas):
    c0, t0 = time.process_time(), time.perf_counter()
    res = peer.tf_sweep(deltas) if model == "tension_field" else peer.membrane_sweep(deltas)
    return time.perf_counter() - t0, time.process_time() - c0, res


def rel(a, b):
    return abs(a / b - 1.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", required=True)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--tol", type=float, default=1e-8, help="scipy's tol (default 1e-8)")
    ap.add_argument("--cli-args", default="", help="extra arguments to both CLI jobs")
    ap.add_argument("--only", choices=list(JOBS))
    a = ap.parse_args()
    peer.TOL = a.tol
    extra = a.cli_args.split()
    rows = []
    for model, (args, lo, hi) in JOBS.items():
        if a.only and a.only != model:
            continue
        deltas = np.array([lo * (hi / lo) ** (i / 199) for i in range(200)])
        ours, theirs, last_ours, last_theirs = [], [], None, None
        for r in range(a.repeat):
            w, c, recs = run_cli(a.bin, args, extra)
            ours.append((w, c))
            last_ours = recs
            print(f"[{model} round {r + 1}] shellindent {w:.3f} s wall, {c:.3f} s CPU",
                  file=sys.stderr, flush=True)
            w, c, res = run_scipy(model, deltas)
            theirs.append((w, c))
            last_theirs = res
            print(f"[{model} round {r + 1}] scipy {w:.3f} s wall, {c:.3f} s CPU",
                  file=sys.stderr, flush=True)
        failed = sum(s is None for s in last_theirs)
        sweep_diff = max(
            (rel(o["force"], s.force), o["delta"])
            for o, s in zip(last_ours, last_theirs)
            if s is not None
        )
        newton = [o["solver"]["newton_iterations"] for o in last_ours]
        nodes = [o["solver"]["nodes"] for o in last_ours]
        # Accuracy against the references.
        _, _, ref_ours = run_cli(a.bin, REF_CMD[model], extra)
        err_ours, err_theirs = 0.0, 0.0
        prev = None
        if model == "axisym":
            for o in ref_ours:
                f = peer.REF_AXISYM[round(o["delta"])]
                err_ours = max(err_ours, rel(o["force"], f))
            for d, f in peer.REF_AXISYM.items():
                prev = peer.membrane_solve_depth(float(d), prev)
                err_theirs = max(err_theirs, rel(prev.force, f))
        else:
            for o in ref_ours:
                f, _, li, lo_ = peer.REF_TF[round(o["delta"])]
                err_ours = max(err_ours, rel(o["force"], f), rel(o["l_inner"], li),
                               rel(o["l_outer"], lo_))
            for d, (f, _, li, lo_) in peer.REF_TF.items():
                s, prev = peer.tf_depth_at_tol(float(d), prev)
                err_theirs = max(err_theirs, rel(s.force, f), rel(s.l_inner, li),
                                 rel(s.l_outer, lo_))
        wo = statistics.median(w for w, _ in ours)
        wt = statistics.median(w for w, _ in theirs)
        co = statistics.median(c for _, c in ours)
        ct = statistics.median(c for _, c in theirs)
        rows.append((model, " ".join(args), wt, ct, failed, wo, co, wt / wo, ct / co,
                     err_theirs, err_ours, sweep_diff, newton, nodes))
        print(json.dumps({"model": model, "scipy_wall_s": wt, "scipy_cpu_s": ct,
                          "shellindent_wall_s": wo, "shellindent_cpu_s": co,
                          "speedup_wall": wt / wo, "speedup_cpu": ct / co,
                          "ref_err_scipy": err_theirs, "ref_err_shellindent": err_ours,
                          "sweep_max_rel_diff_F": sweep_diff[0], "at_delta": sweep_diff[1],
                          "newton_total": sum(newton), "nodes_total": sum(nodes),
                          "scipy_failed": failed, "repeats": a.repeat}), flush=True)
    print()
    print(f"scipy at tol = bc_tol = {a.tol:g}; shellindent at its default --tol"
          + (f" with {a.cli_args}" if a.cli_args else "") + f"; medians of {a.repeat} rounds.")
    print()
    print("| job | scipy wall [s] (CPU) | shellindent wall [s] (CPU) | speed-up wall (CPU) "
          "| max rel. error vs REFERENCE.md: scipy / shellindent | F sweep vs sweep (at Δ) |")
    print("|---|---|---|---|---|---|")
    for (model, cmd, wt, ct, failed, wo, co, sw, sc, et, eo, sd, _, _) in rows:
        fl = f", {failed} failed" if failed else ""
        print(f"| `{cmd}` | {wt:.3f} ({ct:.3f}{fl}) | {wo:.3f} ({co:.3f}) | {sw:.1f}× ({sc:.1f}×) "
              f"| {et:.1e} / {eo:.1e} | {sd[0]:.1e} ({sd[1]:.4g}) |")
    print()
    for (model, _, _, _, _, _, _, _, _, _, _, _, newton, nodes) in rows:
        print(f"{model}: shellindent Newton iterations per depth: total {sum(newton)}, "
              f"median {statistics.median(newton)}, max {max(newton)} "
              f"(first depth {newton[0]}); nodes: total {sum(nodes)}, median "
              f"{statistics.median(nodes)}, max {max(nodes)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
