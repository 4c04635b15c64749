#!/usr/bin/env bash
# The whole sweep jobs as a user runs them, shellindent beside scipy, in one run:
#
#   shellindent ft     --sweep 2.6:1000:200 --log     (onset search and start included)
#   shellindent axisym --sweep 0.05:50:200  --log
#
# against bench/sweeps_scipy.py (scipy.integrate.solve_bvp on the same formulation and
# continuation, tol = bc_tol = 1e-8) on the same depths, rounds interleaved, and the accuracy
# of both against the independent references of bench/REFERENCE.md (bench/sweeps_compare.py
# says exactly what is timed).
#
#   bench/sweeps.sh [R [TOL]]   R = rounds (default 3), TOL = scipy's tol (default 1e-8)
#
# Environment: PYTHON (interpreter for the venv, default python3), CLI_ARGS (extra
# arguments to both shellindent jobs, e.g. "--tol 1e-7").
set -u
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
R="${1:-3}"
TOL="${2:-1e-8}"
# shellcheck source=venv.sh
source "$here/venv.sh"
echo "== cargo build --release -p shellindent" >&2
(cd "$root" && cargo build --quiet --release -p shellindent) || { echo "build failed" >&2; exit 1; }
echo "== $(uptime)" >&2
echo "== scipy $("$venv/bin/python" -c 'import scipy, numpy; print(scipy.__version__, "/ numpy", numpy.__version__)')" >&2
"$venv/bin/python" "$here/sweeps_compare.py" --bin "$root/target/release/shellindent" \
    --repeat "$R" --tol "$TOL" --cli-args "${CLI_ARGS:-}"
echo "== $(uptime)" >&2
