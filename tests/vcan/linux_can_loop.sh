#!/usr/bin/env bash
# rprime-linux cross-built for aarch64, under qemu-user, against
# `rprime-sim --can --lockstep` on vcan0: the embedded-Linux controller on a
# CAN robot. Learns 200 steps, exits, saves; a greedy run (--mode eval)
# loads that table and keeps it bit for bit.
#   linux_can_loop.sh RPRIME_SIM RPRIME_LINUX_AARCH64
# Exit: 0 pass, 1 fail, 77 skip (no CAN in this kernel, no vcan0, or no
# aarch64 build; a failure with RPRIME_VCAN_REQUIRED=1 or
# RPRIME_LOOP_REQUIRED=1).
set -u
sim=$1
prog=$2
iface=${RPRIME_VCAN_IFACE:-vcan0}
skip() {
  if [ "${RPRIME_VCAN_REQUIRED:-0}" = 1 ] || [ "${RPRIME_LOOP_REQUIRED:-0}" = 1 ]; then
    echo "FAIL: required: $*"
    exit 1
  fi
  echo "SKIP: $*"
  exit 77
}
if [ ! -d /proc/net/can ] || ! ip link show "$iface" >/dev/null 2>&1; then
  skip "this kernel has no CAN support or there is no $iface. On a machine without CAN run: tests/vcan/run-in-vm -- ctest -L vcan"
fi
[ -f "$prog" ] || skip "no aarch64 rprime-linux at $prog (cmake --preset aarch64 && cmake --build --preset aarch64 --target rprime-linux)"
command -v qemu-aarch64 >/dev/null || skip "qemu-aarch64 is not installed (tools/install-deps cross)"
work=$(mktemp -d /tmp/rprime-linux-can.XXXXXX)
simpid=
cleanup() { [ -n "$simpid" ] && kill "$simpid" 2>/dev/null; wait 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; echo "--- rprime-sim ---"; cat "$work/sim.log"; exit 1; }
table_crc() {
  /usr/bin/python3 -c 'import sys, zlib; print("0x%08x" % zlib.crc32(open(sys.argv[1], "rb").read()[88:88 + 1040]))' "$1"
}

"$sim" --world corridor --seed 5 --can "$iface" --lockstep > "$work/sim.log" 2>&1 &
simpid=$!
linux() { qemu-aarch64 -L /usr/aarch64-linux-gnu "$prog" "$@"; }
linux --can "$iface" --steps 200 --save "$work/t.rpt" --report-every 100 > "$work/learn.log" 2>&1
rc=$?
cat "$work/learn.log"
[ $rc -eq 0 ] || fail "rprime-linux --can exited $rc"
grep -q "rprime-linux: 200 steps" "$work/learn.log" || fail "did not run 200 steps"
[ -s "$work/t.rpt" ] || fail "no table saved"
crc=$(table_crc "$work/t.rpt")
[ "$crc" != "$(/usr/bin/python3 -c 'import zlib; print("0x%08x" % zlib.crc32(bytes(1040)))')" ] || fail "nothing learned"
linux --can "$iface" --mode eval --load "$work/t.rpt" --steps 50 --save "$work/e.rpt" > "$work/eval.log" 2>&1
rc=$?
cat "$work/eval.log"
[ $rc -eq 0 ] || fail "rprime-linux --can --mode eval exited $rc"
grep -q "rprime-linux: table from $work/t.rpt" "$work/eval.log" || fail "the greedy run did not load the table"
[ "$(table_crc "$work/e.rpt")" = "$crc" ] || fail "the greedy run changed the table"
echo "ok: rprime-linux (aarch64, qemu-user) --can $iface learned 200 steps (table crc $crc) and ran greedily from it"
kill "$simpid"
wait "$simpid"
simpid=
