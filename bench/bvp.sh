#!/usr/bin/env bash
# Benchmark shellindent-bvp against scipy.integrate.solve_bvp on the problems of
# bench/PROBLEMS.md, and print a comparison table.
#
#   bench/bvp.sh [N]          N = repeats per problem (default 20)
#
# Environment: PYTHON (interpreter used to create the venv, default python3),
# BENCH_OUT (directory for the JSON-lines files, default bench/out).
set -u
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
N="${1:-20}"
out="${BENCH_OUT:-$here/out}"
mkdir -p "$out"
# shellcheck source=venv.sh
source "$here/venv.sh"

rust_json="$out/shellindent.jsonl"
scipy_json="$out/scipy.jsonl"
: > "$rust_json"

echo "== shellindent (cargo run --release -p shellindent-bvp --example bench -- --repeat $N)" >&2
if (cd "$root" && cargo run --quiet --release -p shellindent-bvp --example bench -- --repeat "$N") > "$rust_json"; then
    :
else
    echo "warning: Rust benchmark failed or is missing; continuing with scipy only" >&2
fi

echo "== scipy ($("$venv/bin/python" -c 'import scipy; print(scipy.__version__)'))" >&2
"$venv/bin/python" "$here/scipy_bvp.py" --repeat "$N" > "$scipy_json" || { echo "scipy benchmark failed" >&2; exit 1; }

"$venv/bin/python" "$here/compare.py" "$scipy_json" "$rust_json"
