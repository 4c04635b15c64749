#!/usr/bin/env python3
"""Join two JSON-lines benchmark files (scipy and shellindent) by problem name
and print a table: problem | scipy median | shellindent median | ratio | errors.

  python3 bench/compare.py SCIPY.jsonl RUST.jsonl [--markdown]

Each line: {"problem", "median_s", "repeats", "nodes", "max_error", "status", ...}.
Non-JSON lines (cargo chatter, log lines) are ignored. A problem present on only
one side is still listed, with "-" for the missing side. speed-up = scipy time / shellindent
median (> 1 means shellindent is faster).
"""
import argparse
import json
import math
import sys

ORDER = ["exp", "sturm_liouville", "emden", "shock", "big", "nonlinear_bc",
         "bratu_lower", "bratu_upper"]


def load(path):
    rows = {}
    if path is None:
        return rows
    try:
        fh = open(path, encoding="utf-8", errors="replace")
    except OSError as e:
        print(f"warning: cannot read {path}: {e}", file=sys.stderr)
        return rows
    with fh:
        for line in fh:
            line = line.strip()
            if not line.startswith("{"):
                continue
            try:
                r = json.loads(line)
            except json.JSONDecodeError:
                continue
            if isinstance(r, dict) and "problem" in r:
                rows[str(r["problem"])] = r
    return rows


def num(r, key):
    if r is None:
        return None
    v = r.get(key)
    try:
        v = float(v)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def fmt_time(v):
    if v is None:
        return "-"
    if v < 1e-3:
        return f"{v * 1e6:.1f} us"
    if v < 1:
        return f"{v * 1e3:.3f} ms"
    return f"{v:.3f} s"


def fmt_err(v):
    return "-" if v is None else f"{v:.2e}"


def fmt_side(r):
    if r is None:
        return "missing"
    st = r.get("status")
    nodes = r.get("nodes")
    return f"st={st} n={nodes}"


def table(a, b, markdown=False):
    names = [n for n in ORDER if n in a or n in b]
    names += sorted(n for n in set(a) | set(b) if n not in ORDER)
    head = ["problem", "scipy median", "shellindent median", "speed-up",
            "err scipy", "err shellindent", "scipy", "shellindent"]
    rows = []
    for n in names:
        ra, rb = a.get(n), b.get(n)
        ta, tb = num(ra, "median_s"), num(rb, "median_s")
        ratio = f"{ta / tb:.1f}x" if ta and tb else "-"
        rows.append([n, fmt_time(ta), fmt_time(tb), ratio,
                     fmt_err(num(ra, "max_error")), fmt_err(num(rb, "max_error")),
                     fmt_side(ra), fmt_side(rb)])
    if markdown:
        out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        out += ["| " + " | ".join(r) + " |" for r in rows]
        return "\n".join(out)
    w = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(head)]
    line = lambda cells: "  ".join(c.ljust(w[i]) for i, c in enumerate(cells))
    return "\n".join([line(head), line(["-" * x for x in w])] + [line(r) for r in rows])


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("scipy")
    ap.add_argument("rust", nargs="?")
    ap.add_argument("--markdown", action="store_true")
    args = ap.parse_args(argv)
    a, b = load(args.scipy), load(args.rust)
    if not b:
        print("note: no shellindent results found", file=sys.stderr)
    print(table(a, b, args.markdown))


if __name__ == "__main__":
    main()
