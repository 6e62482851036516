# budget: 240
# The README's main job, as a newcomer runs it: tools/quickstart (install,
# release build, `rprime train` in the corridor, summary and plots), then
# the paper's experiment at its settings (`rprime experiment --seeds 30`,
# issue 3's timing target: within 60 s on a 2-core machine), then a check
# that every output exists and summary.json parses.
set -euo pipefail
tools/quickstart
for f in table.rpt windows.csv trajectory.csv world.json summary.json rho.png collisions.png trajectory.png; do
  test -s "rprime-out/quickstart/$f" || { echo "quickstart did not write $f" >&2; exit 1; }
done
build/release/targets/host/rprime eval rprime-out/quickstart/table.rpt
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
