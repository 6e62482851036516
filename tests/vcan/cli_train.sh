#!/usr/bin/env bash
# `rprime train --can` and `rprime eval --can` against `rprime-sim --can
# --lockstep` on vcan0: the host CLI drives a robot on a CAN bus.
#   cli_train.sh RPRIME RPRIME_SIM
# Exit: 0 pass, 1 fail, 77 skip (no CAN in this kernel or no vcan0; a
# failure with RPRIME_VCAN_REQUIRED=1).
set -u
rprime=$1
sim=$2
iface=${RPRIME_VCAN_IFACE:-vcan0}
if [ ! -d /proc/net/can ] || ! ip link show "$iface" >/dev/null 2>&1; then
  why="this kernel has no CAN support or there is no $iface"
  [ "${RPRIME_VCAN_REQUIRED:-0}" = 1 ] && { echo "FAIL: vcan required: $why"; exit 1; }
  echo "SKIP: $why. On a machine without CAN run: tests/vcan/run-in-vm -- ctest -L vcan"
  exit 77
fi
work=$(mktemp -d /tmp/rprime-cli-can.XXXXXX)
simpid=
cleanup() { [ -n "$simpid" ] && kill "$simpid" 2>/dev/null; wait 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; echo "--- rprime-sim ---"; cat "$work/sim.log"; exit 1; }

"$sim" --world corridor --seed 2 --can "$iface" --lockstep --can-trace "$work/trace.csv" > "$work/sim.log" 2>&1 &
simpid=$!
"$rprime" train --can "$iface" --teacher-steps 60 --steps 240 --no-plot --out "$work/train" > "$work/train.log" 2>&1
rc=$?
cat "$work/train.log"
[ $rc -eq 0 ] || fail "rprime train --can exited $rc"
[ -s "$work/train/table.rpt" ] || fail "no table saved"
rows=$(($(wc -l < "$work/trace.csv") - 1))
[ "$rows" -ge 300 ] || fail "the simulator published only $rows cycles for 300 steps"
echo "ok: rprime train --can $iface ran 300 steps against rprime-sim ($rows cycles published)"

"$rprime" eval --can "$iface" --steps 100 "$work/train/table.rpt" > "$work/eval.log" 2>&1
rc=$?
cat "$work/eval.log"
[ $rc -eq 0 ] || fail "rprime eval --can exited $rc"
echo "ok: rprime eval --can $iface"
kill "$simpid"
wait "$simpid"
simpid=
grep -q "motor frames" "$work/sim.log" || fail "rprime-sim printed no summary"
tail -n 1 "$work/sim.log"
exit 0
