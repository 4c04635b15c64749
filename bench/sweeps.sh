#!/usr/bin/env bash
# The two model sweeps (membrane: Δ = linspace(0.05, 50, 200); tension field:
# Δ = geomspace(2.6, 1000, 200); continuation, tol = 1e-6) by shellindent-theory
# (crates/theory/examples/sweeps.rs) and by scipy.integrate.solve_bvp on the same
# formulation (bench/sweeps_scipy.py), and a comparison table.
#
#   bench/sweeps.sh [R [RS]]   R = repeats of the Rust sweeps (default 5),
#                              RS = repeats of the scipy sweeps (default R; a scipy sweep
#                              takes a few seconds, so the same count is affordable)
#
# Environment: PYTHON (interpreter for the venv, default python3), BENCH_OUT (output
# directory, default bench/out), RUST_ROOT (the workspace whose `sweeps` example is run,
# default the repository root of this script).
set -u
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
rust_root="${RUST_ROOT:-$root}"
R="${1:-5}"
RS="${2:-$R}"
out="${BENCH_OUT:-$here/out}"
mkdir -p "$out"
# shellcheck source=venv.sh
source "$here/venv.sh"

rust_json="$out/sweeps_rust.jsonl"
scipy_json="$out/sweeps_scipy.jsonl"
echo "== shellindent ($rust_root: cargo run --release -p shellindent-theory --example sweeps -- --repeat $R)" >&2
(cd "$rust_root" && cargo run --quiet --release -p shellindent-theory --example sweeps -- \
    --repeat "$R" --out "$out/sweeps_rust.json") > "$rust_json" \
    || { echo "the Rust sweeps failed" >&2; exit 1; }
cat "$rust_json" >&2

echo "== scipy $("$venv/bin/python" -c 'import scipy, numpy; print(scipy.__version__, "/ numpy", numpy.__version__)') (bench/sweeps_scipy.py --repeat $RS)" >&2
"$venv/bin/python" "$here/sweeps_scipy.py" --repeat "$RS" --out "$out/sweeps_scipy.json" > "$scipy_json" \
    || { echo "the scipy sweeps failed" >&2; exit 1; }
cat "$scipy_json" >&2

"$venv/bin/python" "$here/sweeps_compare.py" "$scipy_json" "$rust_json" \
    "$out/sweeps_scipy.json" "$out/sweeps_rust.json"
