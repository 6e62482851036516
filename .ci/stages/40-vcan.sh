# budget: 420
# The vcan tests (ctest -L vcan: SocketCAN round trips, filters, error
# frames, down/up, the controller against rprime-sim --can, can-utils and
# python3-can interop, rprime-linux of stage 30's aarch64 build under
# qemu-user against rprime-sim --can) on a real vcan0. Where this kernel has CAN they run
# directly; otherwise (this CI machine) inside a QEMU VM booted from
# Debian's kernel with the root shared over 9p (tests/vcan/run-in-vm).
# RPRIME_VCAN_REQUIRED=1 turns a would-be skip into a failure: never a
# silent pass. Reuses the dev build tree of stage 10.
set -euo pipefail
tools/install-deps build vcan cross  # cross: qemu-aarch64 for rprime-linux
[ -f build/dev/build.ninja ] || cmake --preset dev >/dev/null
cmake --build build/dev --target can_vcan_test rprime-sim rprime
export RPRIME_VCAN_REQUIRED=1
if { ip link show vcan0 || { ip link add dev vcan0 type vcan && ip link set up vcan0; }; } >/dev/null 2>&1; then
  echo "40-vcan: this kernel has CAN: running on the host's vcan0"
  ctest --test-dir build/dev -L vcan --output-on-failure
else
  echo "40-vcan: no CAN in this kernel: running in a VM (tests/vcan/run-in-vm)"
  tests/vcan/run-in-vm --timeout 420 --cwd build/dev -- ctest -L vcan --output-on-failure
fi
