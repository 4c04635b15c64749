#!/usr/bin/env bash
# Benchmark shellindent-bvp against scipy.integrate.solve_bvp on the problems of
# bench/PROBLEMS.md, side by side in one run, and print a comparison table.
#
#   bench/bvp.sh [N]          N = repeats per problem (default 20)
#
# Three solvers, every problem: scipy's solve_bvp at tol = bc_tol = 1e-6; shellindent's
# fourth-order method (the default, Method::Lobatto4) at the same tol; and its sixth-order
# method (Method::Mirk6) at tol $MIRK6_TOL (default 3e-7), a tighter tol because at equal tol
# the sixth-order method picks coarser meshes with larger errors. The table gives, per
# problem, the minimum and median wall time of the solve call over N repeats, the max error
# against the closed form (bench/PROBLEMS.md), and the speed-up of each shellindent variant
# over scipy (by the minimum, which is the least disturbed by other load on a shared
# machine; by the median in brackets). "best" is the faster shellindent variant among those
# at least as accurate as scipy (errors below 1e-14 count as equal: round-off). The Rust side
# runs twice: with the analytic Jacobians its reference problems provide, and with the same
# Jacobian information as scipy's peer (differences where bench/scipy_bvp.py gives no
# fun_jac); the second table is the like-for-like comparison.
#
# Environment: PYTHON (interpreter used to create the venv, default python3),
# BENCH_OUT (directory for the JSON-lines files, default bench/out), MIRK6_TOL.
set -u
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
N="${1:-20}"
MIRK6_TOL="${MIRK6_TOL:-3e-7}"
out="${BENCH_OUT:-$here/out}"
mkdir -p "$out"
# shellcheck source=venv.sh
source "$here/venv.sh"

rust4="$out/shellindent_lobatto4.jsonl"
rust6="$out/shellindent_mirk6.jsonl"
rust4s="$out/shellindent_lobatto4_jacobians_as_scipy.jsonl"
rust6s="$out/shellindent_mirk6_jacobians_as_scipy.jsonl"
scipy_json="$out/scipy.jsonl"
: > "$rust4"
: > "$rust6"
: > "$rust4s"
: > "$rust6s"

echo "== load: $(cat /proc/loadavg 2>/dev/null || uptime)" >&2
(cd "$root" && cargo build --quiet --release -p shellindent-bvp --example bench) || {
    echo "error: cannot build the Rust benchmark (cargo build -p shellindent-bvp --example bench)" >&2
    exit 1
}
bench="$root/target/release/examples/bench"
# Three rounds, each running the three solvers in turn, so that all of them see the same
# load; the table takes the minimum over all rounds and the median of the round medians.
# scipy and numpy are kept to one thread (shellindent is single-threaded).
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1
echo "== scipy $("$venv/bin/python" -c 'import scipy; print(scipy.__version__)'); $N repeats per round, 3 rounds" >&2
: > "$scipy_json"
for round in 1 2 3; do
    echo "== round $round: shellindent 4th order tol 1e-6, 6th order tol $MIRK6_TOL, scipy tol 1e-6" >&2
    "$bench" --repeat "$N" --tol 1e-6 --method lobatto4 >> "$rust4" || { echo "Rust benchmark failed" >&2; exit 1; }
    "$bench" --repeat "$N" --tol "$MIRK6_TOL" --method mirk6 >> "$rust6" || { echo "Rust benchmark failed" >&2; exit 1; }
    "$bench" --repeat "$N" --tol 1e-6 --method lobatto4 --jacobians-as-scipy >> "$rust4s" || { echo "Rust benchmark failed" >&2; exit 1; }
    "$bench" --repeat "$N" --tol "$MIRK6_TOL" --method mirk6 --jacobians-as-scipy >> "$rust6s" || { echo "Rust benchmark failed" >&2; exit 1; }
    "$venv/bin/python" "$here/scipy_bvp.py" --repeat "$N" >> "$scipy_json" || { echo "scipy benchmark failed" >&2; exit 1; }
done
echo "== load: $(cat /proc/loadavg 2>/dev/null || uptime)" >&2

"$venv/bin/python" - "$scipy_json" "$rust4" "$rust6" "$rust4s" "$rust6s" "$MIRK6_TOL" <<'PY'
import json, sys
def load(p):
    rows = {}
    for r in (json.loads(l) for l in open(p) if l.startswith("{")):
        rows.setdefault(r["problem"], []).append(r)
    out = {}
    for name, rs in rows.items():
        r = dict(rs[-1])
        r["min_s"] = min(x["min_s"] for x in rs)
        med = sorted(x["median_s"] for x in rs)
        r["median_s"] = med[len(med) // 2]
        r["max_error"] = max(x["max_error"] for x in rs)
        out[name] = r
    return out
sp, r4, r6, r4s, r6s = (load(p) for p in sys.argv[1:6])
tol6 = sys.argv[6]
def t(v):
    return f"{v*1e6:.1f} us" if v < 1e-3 else f"{v*1e3:.3f} ms"
def table(title, r4, r6):
    print(f"\n{title}")
    head = ["problem", "scipy min (median)", "err scipy", "4th: min", "err 4th", "x 4th",
            f"6th@{tol6}: min", "err 6th", "x 6th", "best"]
    rows = []
    worst = None
    for name, s in sp.items():
        a, b = r4.get(name), r6.get(name)
        if a is None or b is None:
            rows.append([name, "missing"] + [""] * 8)
            continue
        def ratio(r):
            return s["min_s"] / r["min_s"], s["median_s"] / r["median_s"]
        (x4, m4), (x6, m6) = ratio(a), ratio(b)
        floor = max(s["max_error"], 1e-14)
        ok = [(x, lbl) for x, lbl, r in ((x4, "4th", a), (x6, "6th", b))
              if r["max_error"] <= floor and r["status"] == "Converged"]
        best = max(ok) if ok else None
        if best is None:
            worst = 0.0
        elif worst is None or best[0] < worst:
            worst = best[0]
        rows.append([name, f"{t(s['min_s'])} ({t(s['median_s'])})", f"{s['max_error']:.2e}",
                     f"{t(a['min_s'])} n={a['nodes']}", f"{a['max_error']:.2e}", f"{x4:.1f}x ({m4:.1f}x)",
                     f"{t(b['min_s'])} n={b['nodes']}", f"{b['max_error']:.2e}", f"{x6:.1f}x ({m6:.1f}x)",
                     f"{best[0]:.1f}x {best[1]}" if best else "none as accurate"])
    w = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(head)]
    print("  ".join(h.ljust(w[i]) for i, h in enumerate(head)))
    print("  ".join("-" * x for x in w))
    for r in rows:
        print("  ".join(c.ljust(w[i]) for i, c in enumerate(r)))
    if worst is not None:
        print(f"smallest 'best' speed-up over the problems: {worst:.1f}x (min over repeats)")
table("shellindent with the Jacobians of its reference problems (analytic f_y for all but nonlinear_bc)", r4, r6)
table("shellindent with the same Jacobian information as scipy (differences for shock, big, nonlinear_bc, bratu)", r4s, r6s)
PY
