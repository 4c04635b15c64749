#!/usr/bin/env bash
# Do two `shellindent` binaries give the same runs, byte for byte? For a refactoring that must
# not change behaviour (session 9: the split of run/continuation.rs into its phases).
#
# Usage: bench/same_outputs.sh OLD_BINARY NEW_BINARY [WORK_DIR]
#
# Six small runs of examples/small_wrinkling.toml (2144 nodes, about 10 min in all on a loaded
# 2-core machine), each with both binaries: A the whole shell through the onset and the
# switch (eigenpairs predicted), B the same with `predict_onset = false` (the bracket bisected
# on the certificate), C deeper in 4 steps (a cut solve continued, a jump below the bracket),
# D a 10-fold sector run, E a run to half the depth resumed to the full depth on another
# spacing (the resumed step jumps off the branch), F every solve cut at 3 iterations and
# continued. Every file each run writes (force.csv, wrinkles.csv, summary.json, checkpoint.json,
# profiles, spectra, VTU) and its log are compared; exit status 1 if anything differs.
set -euo pipefail
old=$(realpath "$1"); new=$(realpath "$2")
work=${3:-$(mktemp -d)}
example=$(dirname "$0")/../examples/small_wrinkling.toml
cases=$work/cases
mkdir -p "$cases"
cp "$example" "$cases/A.toml"
{ cat "$example"; echo "predict_onset = false"; } > "$cases/B.toml"
{ sed -e 's/depth = 2.0952e-2/depth = 2.856e-2/' "$example"; echo "predict_onset = false"; } > "$cases/C.toml"
{ cat "$example"; printf '[symmetry]\nsectors = 10\n'; } > "$cases/D.toml"
sed -e 's/depth = 2.0952e-2/depth = 1.0476e-2/; s/steps = 4/steps = 2/' "$example" > "$cases/E_first.toml"
cp "$example" "$cases/E.toml"
{ cat "$example"; printf '[solver]\nmax_iter = 3\nmax_continuations = 50\n'; } > "$cases/F.toml"
for side in old new; do
    bin=${!side}
    for c in A B C D E F; do
        out=$work/$side/$c
        mkdir -p "$work/$side"
        if [ "$c" = E ]; then
            "$bin" simulate "$cases/E_first.toml" --out "$out" --fresh > "$work/$side/$c.log" 2>&1
        fi
        "$bin" simulate "$cases/$c.toml" --out "$out" $([ "$c" = E ] || echo --fresh) \
            >> "$work/$side/$c.log" 2>&1
        echo "$side $c done $(date +%T)"
    done
done
bad=0; n=0
for c in A B C D E F; do
    for f in $(cd "$work/old/$c" && ls); do
        n=$((n + 1))
        cmp -s "$work/old/$c/$f" "$work/new/$c/$f" || { echo "differs: $c/$f"; bad=$((bad + 1)); }
    done
    [ "$(ls "$work/old/$c" | wc -l)" = "$(ls "$work/new/$c" | wc -l)" ] \
        || { echo "differs: the files of $c"; bad=$((bad + 1)); }
    diff -q <(sed "s#$work/old/#X/#g" "$work/old/$c.log") <(sed "s#$work/new/#X/#g" "$work/new/$c.log") \
        > /dev/null || { echo "differs: the log of $c"; bad=$((bad + 1)); }
done
echo "$n files and 6 logs compared: $bad differ"
[ "$bad" = 0 ]
