#!/usr/bin/env python3
"""Table of the sweep benchmark (bench/sweeps.sh):

    python3 bench/sweeps_compare.py SCIPY.jsonl RUST.jsonl SCIPY_OUT.json RUST_OUT.json

The .jsonl files hold the timing lines `{"model", "points", "median_s", "repeats"[, "failed"]}`,
the .json files the forces `{"model": [[Δ, F, ...], ...]}` of the last run of each side.
"""
import json
import sys


def lines(path):
    out = {}
    with open(path) as fh:
        for ln in fh:
            ln = ln.strip()
            if ln.startswith("{"):
                d = json.loads(ln)
                out[d["model"]] = d
    return out


def main():
    sp, rs = lines(sys.argv[1]), lines(sys.argv[2])
    with open(sys.argv[3]) as fh:
        sf = json.load(fh)
    with open(sys.argv[4]) as fh:
        rf = json.load(fh)
    print("| model | points | scipy time [s] (repeats, failed) | shellindent time [s] (repeats, failed) "
          "| speed-up (scipy/shellindent) | max rel. diff of F | at Δ |")
    print("|---|---|---|---|---|---|---|")
    for m in ("axisym", "tension_field"):
        if m not in sp or m not in rs:
            print(f"| {m} | missing on one side | | | | | |")
            continue
        a, b = sp[m], rs[m]
        rows_s, rows_r = sf.get(m, []), rf.get(m, [])
        fail_r = sum(r[1] is None for r in rows_r)
        worst, at, both = 0.0, None, 0
        for s, r in zip(rows_s, rows_r):
            if abs(s[0] - r[0]) > 1e-12 * abs(r[0]):
                raise SystemExit(f"{m}: the depth grids differ ({s[0]} vs {r[0]})")
            if s[1] is None or r[1] is None:
                continue
            both += 1
            d = abs(s[1] / r[1] - 1.0)
            if d >= worst:
                worst, at = d, r[0]
        extra = "" if both == a["points"] else f" ({both} depths solved by both)"
        print(f"| {m} | {a['points']} | {a['median_s']:.3g} ({a['repeats']}, {a.get('failed', 0)}) "
              f"| {b['median_s']:.3g} ({b['repeats']}, {fail_r}) | {a['median_s'] / b['median_s']:.1f} "
              f"| {worst:.1e}{extra} | {at:.4g} |")


if __name__ == "__main__":
    main()
