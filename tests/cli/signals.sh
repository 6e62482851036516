#!/usr/bin/env bash
# Signals that end a run on a real link (rprime-sim as the robot): the robot
# is stopped and CLOSEd, the table is saved, no temporary file is left, and
# the exit status is the shell's 128 + signal.
#   signals.sh RPRIME RPRIME_SIM RPRIME_LINUX
#   - rprime train --serial, SIGHUP (a dropped terminal): exit 129, CLOSE, saved
#   - rprime train --tcp, SIGTERM: exit 143, CLOSE, saved
#   - rprime train --tcp, Ctrl-C while the link is down (robot frozen): exit 130 at once
#   - rprime-linux --serial, SIGHUP: stop, CLOSE, saved, exit 0 (a service's clean stop)
#   - rprime-linux --load FIFO: refused at once, exit 1, before the port is opened
# Exit: 0 pass, 1 fail.
set -u
rprime=$1
sim=$2
linux=$3
. "$(dirname "$0")/lib.sh" signals

# Starts rprime-sim with "$@"; waits for `pattern` in its output.
start_sim() {
  local pattern=$1
  shift
  # The previous simulator's log goes first: its lines (it printed the same
  # pattern) would otherwise pass the wait before the new one truncates it.
  rm -f "$work/sim.log"
  "$sim" --world corridor --seed 3 "$@" > "$work/sim.log" 2>&1 &
  simpid=$!
  for _ in $(seq 100); do grep -q "$pattern" "$work/sim.log" && return 0; sleep 0.1; done
  fail "rprime-sim did not start"
}
# Starts `rprime train` on the link given ("--serial P" or "--tcp H:P"),
# long enough never to end by itself, writing $work/NAME and NAME.log;
# sets `pid` and waits until it is connected.
start_train() {
  local name=$1
  shift
  "$rprime" train "$@" --teacher-steps 100000 --steps 1 --no-plot --out "$work/$name" > "$work/$name.log" 2>&1 &
  pid=$!
  wait_for "$work/$name.log" "connected"
}
stop_sim() {
  kill -INT "$simpid"
  wait "$simpid" 2>/dev/null
  simpid=
}

# 1. SIGHUP on a serial link.
start_sim "speed" --pty --link "$work/pioneer"
start_train hup --serial "$work/pioneer"
sleep 1
kill -HUP "$pid"
wait "$pid"
rc=$?
stop_sim
[ $rc -eq 129 ] || fail "SIGHUP: exit $rc, expected 129"
grep -q "robot stopped" "$work/hup.log" || fail "SIGHUP: no 'robot stopped'"
[ -s "$work/hup/table.rpt" ] || fail "SIGHUP: the table was not saved"
grep -q "closes 1" "$work/sim.log" || fail "SIGHUP: the robot got no CLOSE"
ls "$work/hup" | grep -q '\.tmp\.' && fail "SIGHUP: a temporary file was left: $(ls "$work/hup")"
ok "SIGHUP on --serial: exit 129, robot CLOSEd, table saved, no temporary file"

# 2. SIGTERM on TCP.
start_sim "listening on" --tcp 127.0.0.1:0
where=$(grep -o "listening on [^ ]*" "$work/sim.log" | head -n1 | awk '{print $3}')
start_train term --tcp "$where"
sleep 1
kill -TERM "$pid"
wait "$pid"
rc=$?
[ $rc -eq 143 ] || fail "SIGTERM: exit $rc, expected 143"
[ -s "$work/term/table.rpt" ] || fail "SIGTERM: the table was not saved"
ok "SIGTERM on --tcp: exit 143, table saved"

# 3. Ctrl-C while the PSOS link is down (the robot frozen: no SIP).
start_train int --tcp "$where"
sleep 0.5
kill -STOP "$simpid"
wait_for "$work/int.log" "LINK LOST"
sleep 0.5
t0=$(date +%s%N)
kill -INT "$pid"
wait "$pid"
rc=$?
t1=$(date +%s%N)
kill -CONT "$simpid"
stop_sim
ms=$(((t1 - t0) / 1000000))
echo "Ctrl-C with the PSOS link down: exit $rc after $ms ms"
[ $rc -eq 130 ] || fail "Ctrl-C with the link down: exit $rc, expected 130"
# The limit is the machine's, not the program's: after the signal rprime
# needs about 3 ms of CPU (it sees the flag within one 5 ms poll), then
# fsyncs the saved table and its directory (10-70 ms on this disk under
# load). Under `nice -n 19` beside parallel builds, the same 3 ms of work
# took up to 180 ms of wall time between system calls (strace -tt), and a
# run of this test took 1549 ms. A Ctrl-C ignored while the link is down
# waits for the 10 s give-up and exits 1, which the exit status catches.
[ $ms -lt 3000 ] || fail "Ctrl-C with the link down took $ms ms"
grep -q "robot stopped" "$work/int.log" || fail "Ctrl-C: no 'robot stopped'"
ok "Ctrl-C while the --tcp link is down: exit 130 in $ms ms"

# 4. rprime-linux, SIGHUP.
start_sim "speed" --pty --link "$work/pioneer"
"$linux" --serial "$work/pioneer" --save "$work/linux.rpt" --report-every 10 > "$work/linux.log" 2>&1 &
pid=$!
wait_for "$work/linux.log" "step 10 "
kill -HUP "$pid"
wait "$pid"
rc=$?
stop_sim
[ $rc -eq 0 ] || fail "rprime-linux SIGHUP: exit $rc, expected 0"
grep -q "SIGHUP: stopping the robot" "$work/linux.log" || fail "rprime-linux: SIGHUP not reported"
grep -q "saved $work/linux.rpt" "$work/linux.log" || fail "rprime-linux: not saved on SIGHUP"
grep -q "closes 1" "$work/sim.log" || fail "rprime-linux SIGHUP: the robot got no CLOSE"
ok "rprime-linux SIGHUP: robot CLOSEd, table saved, exit 0"

# 5. rprime-linux --load FIFO.
mkfifo "$work/p.rpt"
timeout 10 "$linux" --serial /no/such/tty --load "$work/p.rpt" > "$work/fifo.log" 2>&1
rc=$?
[ $rc -eq 1 ] || fail "rprime-linux --load FIFO: exit $rc, expected 1 (124: it hung)"
grep -q "not a regular file" "$work/fifo.log" || fail "rprime-linux --load FIFO: no reason given"
ok "rprime-linux --load FIFO: refused at once"
exit 0
