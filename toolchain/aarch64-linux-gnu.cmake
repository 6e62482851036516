# 64-bit embedded Linux (ARMv8-A), tested under qemu-aarch64.
set(RPRIME_TRIPLE aarch64-linux-gnu)
set(RPRIME_PROCESSOR aarch64)
set(RPRIME_QEMU_USER qemu-aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/linux-gnu.cmake)
