#!/usr/bin/env bash
# Compiles hal/psos for a Cortex-M0 (arm-none-eabi-g++, freestanding flags)
# and fails if the objects need the heap, exceptions or soft-float helpers.
#   check_freestanding.sh <source dir> <out dir>
set -euo pipefail
src=$1
out=$2
mkdir -p "$out"
cxx=arm-none-eabi-g++
nm=arm-none-eabi-nm
command -v "$cxx" >/dev/null || { echo "SKIP: $cxx not installed"; exit 77; }
for f in "$src"/hal/psos/src/*.cpp; do
  "$cxx" -std=c++20 -mcpu=cortex-m0 -mthumb -Os -ffunction-sections -fno-exceptions -fno-rtti \
    -fno-threadsafe-statics -Wall -Wextra -Wconversion -Wsign-conversion -Wdouble-promotion -Werror \
    -I"$src"/hal/psos/include -I"$src"/hal/include -I"$src"/core/include -c "$f" -o "$out/$(basename "$f" .cpp).o"
done
bad=$("$nm" -C "$out"/*.o | awk '$1 == "U" {print $2}' | grep -E '^(malloc|free|calloc|realloc|operator new|__cxa_throw|__cxa_allocate_exception|__aeabi_[fd]|__aeabi_[ui]2[fd]|__aeabi_[fd]2)' || true)
if [ -n "$bad" ]; then
  echo "hal/psos needs forbidden symbols on Cortex-M0:"
  echo "$bad"
  exit 1
fi
echo "hal/psos builds for Cortex-M0: no heap, no exceptions, no floating point"
