# budget: 540
# Every cross target: configure, build and run its ctest on the emulated
# target (Cortex-M0/M3 on QEMU mps2-an385, M4F on mps2-an386, armhf and
# aarch64 under qemu-user), then print the size, stack and
# instructions-per-step figures. docs/TARGETS.md explains them.
set -euo pipefail
tools/install-deps build cross
jobs=$(nproc)
for p in cortex-m4f cortex-m0 cortex-m3 armhf aarch64; do
  echo "::: cross: $p"
  start=$(date +%s)
  cmake --preset "$p" >/dev/null
  cmake --build --preset "$p" -j"$jobs"
  ctest --preset "$p" -j"$jobs"
  echo "::: cross: $p done in $(( $(date +%s) - start ))s"
done

echo "::: figures"
for p in cortex-m0 cortex-m3 cortex-m4f; do
  echo "--- $p: core library (arm-none-eabi-size -t, all objects)"
  arm-none-eabi-size -t "build/$p/core/librprime_core.a" | tail -n1
  echo "--- $p: the paper agent linked alone (step_probe)"
  cat "build/$p/targets/cortex-m/probe/step_probe.size.txt"
  machine=mps2-an385
  [ "$p" != cortex-m4f ] || machine=mps2-an386
  RPRIME_QEMU_OPTS="-icount shift=7,align=off" \
    toolchain/qemu-cortex-m "$machine" "build/$p/targets/cortex-m/probe/step_probe"
done
echo "--- cortex-m4f: firmware images"
cat build/cortex-m4f/targets/cortex-m/firmware/rprime_firmware.size.txt
cat build/cortex-m4f/targets/cortex-m/firmware/rprime_firmware_qemu.size.txt
cat build/cortex-m4f/targets/cortex-m/firmware/rprime_firmware_roaming.size.txt
cat build/cortex-m4f/targets/cortex-m/firmware/rprime_firmware_roaming_qemu.size.txt
for fw in rprime_firmware_qemu rprime_firmware_roaming_qemu; do
  toolchain/qemu-cortex-m mps2-an386 "build/cortex-m4f/targets/cortex-m/firmware/$fw" 400 2>&1 |
    grep -E "stack high-water|SIPs sent|table crc|loop"
done
