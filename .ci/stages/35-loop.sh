# budget: 240
# The cross-compiled programs in the loop (ctest -L loop, tests/loop): the
# board firmware built by stage 30 (build/cortex-m4f) runs under QEMU
# (targets/cortex-m/run-board) against this tree's rprime-sim: it learns
# >= 600 steps, saves to a flash file and resumes from it, stops and
# reconnects when the simulator is killed, and keeps a real-time 9600 baud
# link at 10 SIPs/s, and learns the same table as `rprime run --learn
# --serial` on the same lock-step SIPs (700 steps, its periodic save off;
# the firmware's run is made again, up to three times, when the simulator
# stepped the world without a command); the roaming image (the
# recommended learner) learns 700 steps, saves and boots its table;
# rprime-linux of stage 30's armhf
# and aarch64 builds runs under qemu-user against rprime-sim on a pty:
# learn, save, restart, resume; the simulator killed, the link reopened.
# RPRIME_LOOP_REQUIRED=1: a missing cross build fails instead of skipping.
# The CAN case runs in stage 40's VM (label vcan). Reuses the dev build
# tree of stage 10. About 150 s of tests, run serially (the roaming case
# about 30 s of it; a parity rerun about 25 s more each).
set -euo pipefail
tools/install-deps build cross
[ -f build/dev/build.ninja ] || cmake --preset dev >/dev/null
cmake --build build/dev --target rprime-sim rprime
export RPRIME_LOOP_REQUIRED=1
start=$(date +%s)
ctest --test-dir build/dev -L loop -LE vcan --output-on-failure
echo "::: loop: $(( $(date +%s) - start )) s"
