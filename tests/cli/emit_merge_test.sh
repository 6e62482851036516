#!/bin/sh
# emit-jobs -> GNU parallel -> merge gives the in-process sweep's outputs,
# byte for byte (summary.json, runs.csv, windows.csv, trajectory.csv).
#   emit_merge_test.sh RPRIME
# Skips (77) when GNU parallel is missing (tools/install-deps build).
set -eu
rprime=$1
command -v parallel >/dev/null 2>&1 || { echo "SKIP: GNU parallel not installed (tools/install-deps build)"; exit 77; }
dir=$(mktemp -d /tmp/rprime_emit_merge_XXXXXX)
trap 'rm -rf "$dir"' EXIT
cd "$dir"
sweep="--sweep --seeds 2 --teacher-steps 200 --steps 500 --eval-episodes 2 --eval-steps 200
       --variant r,q,rprime-acted,q+reflex --world corridor,cluttered --no-plot"
# shellcheck disable=SC2086
"$rprime" experiment $sweep --jobs 2 --out inproc > inproc.txt
# shellcheck disable=SC2086
"$rprime" experiment $sweep --emit-jobs jobs.txt --results results > emit.txt
lines=$(wc -l < jobs.txt)
[ "$lines" -eq 16 ] || { echo "FAIL: expected 16 job lines (2 worlds x 4 arms x 2 seeds), got $lines"; exit 1; }
parallel --jobs 2 --halt now,fail=1 < jobs.txt > jobs.log
"$rprime" experiment --merge results --out merged --no-plot > merged.txt
for f in summary.json runs.csv windows.csv trajectory.csv world.json; do
  cmp "inproc/$f" "merged/$f" || { echo "FAIL: merged $f differs from the in-process sweep"; exit 1; }
done
# A missing run file is refused with its name.
rm results/runs/0-0-1.json
if "$rprime" experiment --merge results --out broken --no-plot > broken.txt 2>&1; then
  echo "FAIL: merge with a missing run file succeeded"; exit 1
fi
grep -q "0-0-1.json: missing" broken.txt || { echo "FAIL: the missing file is not named"; cat broken.txt; exit 1; }
echo "emit -> parallel -> merge: $lines jobs, outputs identical"
