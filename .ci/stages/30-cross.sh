# budget: 900
# Every cross target: configure, build and run its ctest on the emulated
# target (Cortex-M0/M3 on QEMU mps2-an385, M4F on mps2-an386, armhf and
# aarch64 under qemu-user), then print the size and stack figures.
set -euo pipefail
tools/install-deps build cross
presets=(cortex-m0 cortex-m3 cortex-m4f armhf aarch64)
for p in "${presets[@]}"; do
  echo "::: cross: $p"
  start=$(date +%s)
  cmake --preset "$p" >/dev/null
  cmake --build --preset "$p" -j"$(nproc)"
  ctest --preset "$p" -j"$(nproc)"
  echo "::: cross: $p done in $(( $(date +%s) - start ))s"
done
for p in cortex-m0 cortex-m3 cortex-m4f; do
  report=build/$p/rprime-size-report.txt
  if [ -f "$report" ]; then
    echo "::: size report ($p)"
    cat "$report"
  fi
done
