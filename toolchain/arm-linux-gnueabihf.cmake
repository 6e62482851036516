# 32-bit embedded Linux (ARMv7-A, hard float), tested under qemu-arm.
set(RPRIME_TRIPLE arm-linux-gnueabihf)
set(RPRIME_PROCESSOR arm)
set(RPRIME_QEMU_USER qemu-arm)
include(${CMAKE_CURRENT_LIST_DIR}/linux-gnu.cmake)
