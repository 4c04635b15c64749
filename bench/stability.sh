#!/usr/bin/env bash
# Issue 12's benchmark: `shellindent stability` over 50 values of τ (the CLI job a user
# runs, output included), target under 5 s:
#
#   shellindent stability --tau 26.2:378:50 --log --json --threads N
#
# for N = the available cores (the default of the program) and N = 1, each R times.
# Prints per run the wall time, the CPU time (user + system), the thread count, CPU/threads
# (the wall time to expect on an idle machine: on a shared machine the wall time measures
# the other jobs too) and `uptime` before and after. There is no peer program for this
# onset (scipy has no banded generalized eigensolver on this problem), so nothing runs side
# by side; the independent checks of the numbers are the tests (dense Chebyshev method,
# coupled boundary-value problem).
#
#   bench/stability.sh [R [COUNT LO HI]]   R = rounds (default 1), range default 50 26.2 378
#
# Environment: OUT (file for the last run's JSON, default /tmp/shellindent_stability_bench.json).
set -u
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
R="${1:-1}"
COUNT="${2:-50}"
LO="${3:-26.2}"
HI="${4:-378}"
out="${OUT:-/tmp/shellindent_stability_bench.json}"
echo "== cargo build --release -p shellindent" >&2
(cd "$root" && cargo build --quiet --release -p shellindent) || { echo "build failed" >&2; exit 1; }
bin="$root/target/release/shellindent"
cores="$(nproc 2>/dev/null || echo 1)"
for ((r = 1; r <= R; r++)); do
    for n in "$cores" 1; do
        before="$(uptime)"
        # bash's time: real, user, sys in seconds.
        TIMEFORMAT='%R %U %S'
        t="$({ time "$bin" stability --tau "$LO:$HI:$COUNT" --log --json --threads "$n" >"$out" 2>/dev/null; } 2>&1)" || {
            echo "shellindent stability failed (threads $n)" >&2
            exit 1
        }
        read -r wall user sys <<<"$t"
        awk -v w="$wall" -v u="$user" -v s="$sys" -v n="$n" -v c="$COUNT" -v b="$before" -v a="$(uptime)" 'BEGIN {
            cpu = u + s
            printf "%d values of tau, %d thread(s): wall %.2f s (%.2f x the 5 s target for 50), CPU %.2f s, CPU/threads %.2f s (%.2f x the target)\n", c, n, w, w / (0.1 * c), cpu, cpu / n, cpu / n / (0.1 * c)
            printf "   uptime before: %s\n   uptime after:  %s\n", b, a
        }'
        if [ "$n" = 1 ] && [ "$cores" = 1 ]; then break; fi
    done
done
echo "== the last run's output: $out" >&2
