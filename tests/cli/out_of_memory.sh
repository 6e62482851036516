#!/usr/bin/env bash
# A legal but dense .map under address-space limits (ulimit -v): at every
# limit `rprime train` either succeeds with all of its outputs, or fails
# with "out of memory", exit 1 and none of them (no table, no half of the
# run folder, no temporary file); it never aborts (exit 134). At the
# smallest limits `rprime-sim` refuses the map the same way. A dense TOML
# world, whose parser runs out first, fails the same way.
#   out_of_memory.sh RPRIME RPRIME_SIM [sanitized]
# "sanitized": the programs are built with ASan/TSan, which reserve more
# address space than any limit leaves: skipped.
# Exit: 0 pass, 1 fail, 77 skipped.
set -u
rprime=$1
sim=$2
[ "${3:-}" = sanitized ] && { echo "skipped: sanitizer builds cannot run under ulimit -v"; exit 77; }
. "$(dirname "$0")/lib.sh" out-of-memory

# The size limit, from the refusal of a sparse file just over any sane one.
truncate -s 1G "$work/huge.map"
"$rprime" train --world "$work/huge.map" --no-plot --out "$work/huge" > "$work/huge.log" 2>&1
limit=$(grep -o 'limit [0-9]*' "$work/huge.log" | head -n1 | awk '{print $2}')
[ -n "$limit" ] || fail "a 1 GiB .map was not refused by size"
rm -f "$work/huge.map"
# The densest legal map of 1 MiB (within any limit worth having): 8-byte
# lines, a robot home in a 100 m room far from the ticks. Memory grows
# with the walls, so a small map under small limits tells the same as a
# large one, in seconds (a Debug build included).
bytes=1048576
[ "$limit" -ge $bytes ] || fail "the .map size limit ($limit bytes) is below 1 MiB"
awk -v n=$(((bytes - 200) / 8)) 'BEGIN {
  print "2D-Map"; print "Cairn: RobotHome 50000 50000 0"; print "LINES"
  print "0 0 100000 0"; print "100000 0 100000 100000"; print "100000 100000 0 100000"; print "0 100000 0 0"
  for (i = 0; i < n; i++) printf "%d 1 %d 2\n", i % 10, i % 10
}' > "$work/dense.map"

# Runs "$@" under ulimit -v MIB (first argument), output in the file $LOG.
limited() {
  local mb=$1
  shift
  (ulimit -v $((mb * 1024)) && exec "$@") > "$LOG" 2>&1
}
# The address space a small world needs: the smallest limit (8 MiB steps)
# at which "$@" --world corridor succeeds.
base_of() {
  local mb
  for mb in $(seq 16 8 1024); do
    LOG="$work/base.log" limited "$mb" "$@" --world corridor && { echo "$mb"; return; }
  done
  echo "FAIL: $* --world corridor does not succeed under 1 GiB: $(tail -n3 "$work/base.log")" >&2
  return 1
}
short_train=(train --teacher-steps 20 --steps 20 --no-plot)
base=$(base_of "$rprime" "${short_train[@]}" --out "$work/base") || exit 1
echo "the corridor trains under ulimit -v $base MiB; the map is 1 MiB"

outputs="table.rpt windows.csv trajectory.csv world.json summary.json"
# Trains on world file $1 under growing limits above the corridor's: each
# run either fails with "out of memory", exit 1 and no outputs, or succeeds
# with all of them (and ends the sweep). Both must happen.
sweep() {
  local world=$1 name k mb out rc left refused=0 trained=0
  name=$(basename "$world")
  for k in 1 2 4 8 16 24 32 48 64 96 128 192 256 384 512; do
    mb=$((base + k))
    out="$work/$name.run$k"
    LOG="$out.log" limited "$mb" "$rprime" "${short_train[@]}" --world "$world" --out "$out"
    rc=$?
    if [ $rc -eq 0 ]; then
      for f in $outputs; do [ -s "$out/$f" ] || fail "$name, $mb MiB: exit 0 without $f"; done
      python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$out/world.json" 2>/dev/null ||
        fail "$name, $mb MiB: world.json is not complete JSON"
      trained=1
      echo "$name, $mb MiB: trained, all outputs"
      break
    fi
    [ $rc -eq 1 ] || fail "$name, $mb MiB: exit $rc, expected 0 or 1 (134: an uncaught std::bad_alloc): $(tail -n3 "$out.log")"
    grep -q "out of memory" "$out.log" || fail "$name, $mb MiB: exit 1 without 'out of memory': $(tail -n3 "$out.log")"
    left=$(ls -A "$out" 2>/dev/null)
    [ -z "$left" ] || fail "$name, $mb MiB: out of memory, yet it left: $left"
    refused=$((refused + 1))
    echo "$name, $mb MiB: out of memory, nothing written"
  done
  [ $refused -gt 0 ] || fail "$name: no limit was too small: the test did not exercise the failure"
  [ $trained -gt 0 ] || fail "$name: no limit up to $mb MiB was enough to train"
  ok "rprime train --world $name: $refused limits refused cleanly, then trained with every output"
}
sweep "$work/dense.map"

# A TOML world of one dense polyline (700 KB, within the TOML size limit):
# the TOML parser's own tree is what outgrows the smaller limits, so its
# failure must also read "out of memory", not a load error.
awk -v n=120000 'BEGIN {
  print "name = \"dense\""
  print "[[wall]]"; print "points = [[0, 0], [100000, 0], [100000, 100000], [0, 100000]]"; print "closed = true"
  printf "[[wall]]\npoints = ["
  for (i = 0; i < n; i++) printf "[%d, 1], ", i % 10
  print "[0, 2]]"
}' > "$work/dense.toml"
sweep "$work/dense.toml"

sim_run=("$sim" --tcp 127.0.0.1:0 --duration 0.1)
sim_base=$(base_of "${sim_run[@]}") || exit 1
LOG="$work/sim.log" limited $((sim_base + 1)) "${sim_run[@]}" --world "$work/dense.map"
rc=$?
[ $rc -eq 1 ] || fail "rprime-sim under $((sim_base + 1)) MiB: exit $rc, expected 1"
grep -q "rprime-sim: out of memory" "$work/sim.log" || fail "rprime-sim: no 'out of memory': $(tail -n3 "$work/sim.log")"
ok "rprime-sim: out of memory, exit 1"
exit 0
