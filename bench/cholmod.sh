#!/usr/bin/env bash
# faer's sparse Cholesky (the simulator's Newton iteration) beside SuiteSparse CHOLMOD on the
# same matrices in the same run (issue 6). Results and machine notes: bench/CHOLMOD.md.
#
#   bench/cholmod.sh
#
# 1. installs libsuitesparse-dev and libopenblas-dev with apt-get when cholmod.h or
#    libopenblas is missing (needs root);
# 2. compiles bench/cholmod/cholmod_factor.c with gcc against CHOLMOD and OpenBLAS;
# 3. per size, runs `cargo bench -p shellindent-sim --bench newton_iteration` with
#    SHELLINDENT_BENCH_NODES=<size> and SHELLINDENT_BENCH_EXPORT, which writes the factorized
#    Hessian (Matrix Market), faer's nested-dissection ordering and faer's timing (JSON),
# 4. and right after it factorizes that matrix with CHOLMOD: AMD, METIS, and faer's own
#    ordering ("given"), with as many repeats as the Rust bench (minimum time);
# 5. prints the table.
#
# Environment: SHELLINDENT_BENCH_NODES (sizes, default the bench's 10k,40k,160k),
# CHOLMOD_BENCH_DIR (work folder, default target/cholmod), CC (default gcc).
# OPENBLAS_* / OMP_* are passed through untouched and reported.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
work="${CHOLMOD_BENCH_DIR:-$root/target/cholmod}"
exp="$work/export"
mkdir -p "$work" "$exp"
load_start="$(cut -d' ' -f1-3 /proc/loadavg)"

if [ ! -f /usr/include/suitesparse/cholmod.h ] || ! compgen -G '/usr/lib/*/libopenblas.so' >/dev/null; then
    echo "== apt-get install libsuitesparse-dev libopenblas-dev" >&2
    apt-get update >&2
    DEBIAN_FRONTEND=noninteractive apt-get install -y libsuitesparse-dev libopenblas-dev >&2
fi

bin="$work/cholmod_factor"
echo "== ${CC:-gcc} -O2 bench/cholmod/cholmod_factor.c" >&2
"${CC:-gcc}" -O2 -Wall -I/usr/include/suitesparse -o "$bin" "$here/cholmod/cholmod_factor.c" \
    -lcholmod -lopenblas -lm

rm -f "$exp"/hessian_*.mtx "$exp"/perm_*.txt "$exp"/faer_*.json "$exp"/cholmod_*.jsonl
(cd "$root" && cargo bench -q -p shellindent-sim --bench newton_iteration --no-run) >&2
: > "$work/faer_bench.txt"
# One size at a time, CHOLMOD right after faer on the same matrix, so that the two timings of a
# ratio are taken within a minute or two of each other on this shared machine.
sizes="${SHELLINDENT_BENCH_NODES:-10000,40000,160000}"
for n in ${sizes//,/ }; do
    echo "== SHELLINDENT_BENCH_NODES=$n SHELLINDENT_BENCH_EXPORT=$exp cargo bench -p shellindent-sim --bench newton_iteration" >&2
    (cd "$root" && SHELLINDENT_BENCH_NODES="$n" SHELLINDENT_BENCH_EXPORT="$exp" \
        cargo bench -q -p shellindent-sim --bench newton_iteration) | tee -a "$work/faer_bench.txt"
    for js in "$exp"/faer_*.json; do
        nn="$(basename "$js" .json)"; nn="${nn#faer_}"
        [ -f "$exp/cholmod_$nn.jsonl" ] && continue
        reps="$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["reps"])' "$js")"
        echo "== cholmod_factor hessian_$nn.mtx amd,metis,given $reps" >&2
        "$bin" "$exp/hessian_$nn.mtx" amd,metis,given "$reps" "$exp/perm_$nn.txt" \
            > "$exp/cholmod_$nn.jsonl.tmp"
        mv "$exp/cholmod_$nn.jsonl.tmp" "$exp/cholmod_$nn.jsonl"
        cat "$exp/cholmod_$nn.jsonl" >&2
    done
done

python3 - "$exp" <<'PY'
import glob, json, os, sys
exp = sys.argv[1]
rows = []
for js in glob.glob(os.path.join(exp, "faer_*.json")):
    f = json.load(open(js))
    nn = f["nodes"]
    ch = {}
    env = {}
    for line in open(os.path.join(exp, f"cholmod_{nn}.jsonl")):
        d = json.loads(line)
        if d.get("kind") == "env":
            env = d
        else:
            ch[d["ordering"]] = d
    rows.append((nn, f, ch, env))
rows.sort(key=lambda r: r[0])
if rows:
    e = rows[0][3]
    print(f"CHOLMOD {e.get('cholmod')}, {e.get('openblas_config')}, OpenBLAS threads "
          f"{e.get('openblas_threads')} (OPENBLAS_NUM_THREADS={e.get('OPENBLAS_NUM_THREADS')}, "
          f"OMP_NUM_THREADS={e.get('OMP_NUM_THREADS')}, OPENBLAS_CORETYPE={e.get('OPENBLAS_CORETYPE')}); "
          f"faer rayon threads {rows[0][1]['threads']}")
def t(d):
    return f"{d['factorize_s']:.3f}" if d and "factorize_s" in d else "n/a"
def z(d, k="factor_nnz_stored"):
    return f"{int(d[k]):,}" if d and k in d else "n/a"
def ok(d):
    return d and "factorize_s" in d and d.get("posdef")
print()
print("Numeric factorization, minimum over the bench's repeats (nnz = stored entries of L,"
      " supernodal padding included, as faer counts them):")
print()
print("| nodes | DOFs | faer (METIS) factor s | faer nnz | CHOLMOD AMD s | nnz | CHOLMOD METIS s | nnz | ratio faer/CHOLMOD |")
print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for nn, f, ch, _ in rows:
    a, m = ch.get("amd"), ch.get("metis")
    best = min([d["factorize_s"] for d in (a, m) if ok(d)], default=None)
    ratio = f"{f['faer_factor_s'] / best:.2f}" if best else "n/a"
    print(f"| {nn} | {f['dofs']} | {f['faer_factor_s']:.3f} | {f['faer_factor_nnz']:,} | {t(a)} | {z(a)} | "
          f"{t(m)} | {z(m)} | {ratio} |")
print()
print("ratio = faer / the faster of CHOLMOD AMD and CHOLMOD METIS.")
print()
print("Same ordering (CHOLMOD given the ordering faer used: METIS on the entity graph), exact nnz(L) (Common->lnz) and flops (Common->fl), analysis times:")
print()
print("| nodes | CHOLMOD given-ordering s | stored nnz | ratio faer/CHOLMOD same ordering | exact nnz(L) given / AMD / METIS | GFlop given / AMD / METIS | faer symbolic s | CHOLMOD analyze s given / AMD / METIS | supernodal faer / CHOLMOD | max err of solve (x=1) |")
print("|---:|---:|---:|---:|---|---|---:|---|---|---|")
for nn, f, ch, _ in rows:
    g, a, m = ch.get("given"), ch.get("amd"), ch.get("metis")
    ratio = f"{f['faer_factor_s'] / g['factorize_s']:.2f}" if ok(g) else "n/a"
    ex = " / ".join(z(d, "factor_nnz_exact") for d in (g, a, m))
    fl = " / ".join(f"{d['flops'] / 1e9:.1f}" if d and "flops" in d else "n/a" for d in (g, a, m))
    an = " / ".join(f"{d['analyze_s']:.3f}" if d and "analyze_s" in d else "n/a" for d in (g, a, m))
    sup = "yes" if f["faer_supernodal"] else "no"
    csup = "/".join(("yes" if d["is_super"] else "no") if d and "is_super" in d else "n/a" for d in (g, a, m))
    err = " / ".join(f"{d['solve_max_err']:.1e}" if d and "solve_max_err" in d else "n/a" for d in (g, a, m))
    print(f"| {nn} | {t(g)} | {z(g)} | {ratio} | {ex} | {fl} | {f['faer_symbolic_s']:.3f} | {an} | {sup} / {csup} | {err} |")
for nn, f, ch, _ in rows:
    for name, d in ch.items():
        if "error" in d or not d.get("posdef", True):
            print(f"note: {nn} nodes, CHOLMOD {name}: {d}")
    if not f.get("spd", True):
        print(f"note: {nn} nodes: faer reported the Hessian not positive definite")
PY
echo
echo "load average (1, 5, 15 min) at the start: $load_start; at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
