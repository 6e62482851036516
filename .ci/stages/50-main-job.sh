# budget: 360
# The README's main job, as a newcomer runs it: tools/quickstart (install,
# release build, the default learner and the paper's R' trained from one
# seed in the corridor and evaluated greedily, summaries side by side,
# plots), then
# the paper's experiment at its settings (`rprime experiment --seeds 30`,
# whose target is 60 s on a 2-core machine), then a check
# that every output exists and summary.json parses.
set -euo pipefail
mkdir -p rprime-out
tools/quickstart | tee rprime-out/quickstart.txt
for arm in default paper; do
  for f in table.rpt windows.csv trajectory.csv world.json summary.json rho.png collisions.png trajectory.png \
           eval/summary.json eval/trajectory.csv eval/trajectory.png; do
    test -s "rprime-out/quickstart/$arm/$f" || { echo "quickstart did not write $arm/$f" >&2; exit 1; }
  done
done
grep -q "greedy: collision steps per 1000" rprime-out/quickstart.txt || { echo "quickstart printed no side-by-side summary" >&2; exit 1; }
/usr/bin/python3 -c "import json; s=json.load(open('rprime-out/quickstart/default/summary.json')); assert s['learner']=='default', s['learner']; p=json.load(open('rprime-out/quickstart/paper/summary.json')); assert p['learner']=='paper'; print('quickstart: default and paper summaries ok')"
out=rprime-out/ci-experiment
rm -rf "$out"
start=$(date +%s%N)
build/release/targets/host/rprime experiment --seeds 30 --out "$out"
took_ms=$(( ($(date +%s%N) - start) / 1000000 ))
echo "::: rprime experiment --seeds 30 took ${took_ms} ms (target: 60 s on 2 cores)"
for f in runs.csv windows.csv summary.json rho.png collisions.png trajectory.png; do
  test -s "$out/$f" || { echo "experiment did not write $f" >&2; exit 1; }
done
/usr/bin/python3 -c "import json,sys; s=json.load(open('$out/summary.json')); assert s['schema']=='rprime-experiment/3'; print('summary.json ok:', len(s['conditions']), 'condition(s)')"
