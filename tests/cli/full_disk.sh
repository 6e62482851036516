#!/usr/bin/env bash
# A checkpoint onto a full disk: `rprime train --tcp` loses its robot (the
# simulator frozen), gives up, and saves its table onto a tmpfs with no
# space left. The save fails, so it must say "checkpoint not saved", never
# "checkpoint saved", and exit 1.
#   full_disk.sh RPRIME RPRIME_SIM
# The full tmpfs is mounted in a private mount namespace (unshare -r -m);
# where that is not allowed the test is skipped (exit 77).
# Exit: 0 pass, 1 fail, 77 skipped.
set -u
rprime=$1
sim=$2
. "$(dirname "$0")/lib.sh" full-disk

mkdir "$work/full"
# A 64 KiB tmpfs filled to the last block: files can be created (the
# preflight's temporary file is empty), but no byte can be written.
fill='mount -t tmpfs -o size=64k tmpfs "$0" && { dd if=/dev/zero of="$0/blob" bs=4k 2>/dev/null; true; }'
if ! unshare -r -m sh -c "$fill"' && ! printf x >> "$0/probe" 2>/dev/null' "$work/full" 2>/dev/null; then
  echo "skipped: cannot mount a full tmpfs in a private mount namespace here"
  exit 77
fi

"$sim" --world corridor --seed 3 --tcp 127.0.0.1:0 > "$work/sim.log" 2>&1 &
simpid=$!
wait_for "$work/sim.log" "listening on"
where=$(grep -o "listening on [^ ]*" "$work/sim.log" | head -n1 | awk '{print $3}')

unshare -r -m sh -c "$fill"' && exec "$@"' "$work/full" \
  "$rprime" train --tcp "$where" --teacher-steps 100000 --steps 1 --no-plot --give-up 0.5 \
  --out "$work/out" --save "$work/full/table.rpt" > "$work/train.log" 2>&1 &
pid=$!
wait_for "$work/train.log" "connected"
sleep 0.5
kill -STOP "$simpid"
wait "$pid"
rc=$?
kill -CONT "$simpid"

grep -q "LINK LOST\|link down\|gave up" "$work/train.log" || fail "the link was not lost (exit $rc)"
grep -q "checkpoint saved" "$work/train.log" && fail "'checkpoint saved' printed though the disk is full"
grep -q "checkpoint not saved" "$work/train.log" || fail "the failed save is not reported"
grep -q "No space left" "$work/train.log" || fail "the reason (ENOSPC) is not named"
[ $rc -eq 1 ] || fail "exit $rc, expected 1"
echo "ok: a checkpoint onto a full disk is reported as not saved, exit 1"
exit 0
