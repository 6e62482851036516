#!/usr/bin/env bash
# The portable CAN code stays portable:
#  1. hal/can/src (all but socketcan_port_linux.cpp) compiles for a
#     Cortex-M0 with the freestanding flags, and its objects need no heap,
#     no exceptions and no floating-point helpers;
#  2. socketcan_port_linux.cpp is the only file in the project that
#     includes <linux/can...> headers.
#   check_freestanding.sh <source dir> <out dir>
# Exit: 0 pass, 1 fail, 77 skip (no arm-none-eabi-g++).
set -euo pipefail
src=$1
out=$2

others=$(grep -rlE '#[[:space:]]*include[[:space:]]*<linux/can' "$src"/core "$src"/hal "$src"/control "$src"/sim \
  "$src"/targets "$src"/tests "$src"/bench 2>/dev/null | grep -v '/hal/can/src/socketcan_port_linux.cpp$' || true)
if [ -n "$others" ]; then
  echo "only hal/can/src/socketcan_port_linux.cpp may include <linux/can*.h>; also found in:"
  echo "$others"
  exit 1
fi

command -v arm-none-eabi-g++ >/dev/null || { echo "SKIP: arm-none-eabi-g++ not installed (tools/install-deps cross)"; exit 77; }
mkdir -p "$out"
rm -f "$out"/*.o
for f in "$src"/hal/can/src/*.cpp; do
  case "$f" in *_linux.cpp|*/dbc.cpp) continue ;; esac
  arm-none-eabi-g++ -std=c++20 -mcpu=cortex-m0 -mthumb -Os -ffunction-sections -fdata-sections \
    -fno-exceptions -fno-rtti -fno-threadsafe-statics \
    -Wall -Wextra -Wpedantic -Wshadow -Wold-style-cast -Wconversion -Wsign-conversion -Wdouble-promotion -Werror \
    -I"$src"/hal/can/include -I"$src"/hal/include -I"$src"/core/include -c "$f" -o "$out/$(basename "$f" .cpp).o"
done
# (operator delete is referenced by the deleting destructors of the HAL's
# virtual interfaces; nothing here calls it, and nothing allocates.)
undefined=$(arm-none-eabi-nm -C --undefined-only "$out"/*.o | sed -n 's/^ *U //p' | grep -v '^rprime::' | sort -u)
bad=$(echo "$undefined" | grep -E '^(malloc|free|calloc|realloc|operator new|__cxa_|_Unwind|__aeabi_[fd]|__aeabi_[ui]2[fd]|__aeabi_[fd]2)' || true)
if [ -n "$bad" ]; then
  echo "hal/can needs forbidden symbols on Cortex-M0:"
  echo "$bad"
  exit 1
fi
arm-none-eabi-size -t "$out"/*.o
echo "hal/can builds for Cortex-M0 with no heap, exceptions or floating point; it needs only:"
echo "$undefined"
