# Cortex-M3 (armv7-m, no FPU), tested on QEMU mps2-an385.
set(RPRIME_CPU_FLAGS "-mcpu=cortex-m3 -mthumb -mfloat-abi=soft")
set(RPRIME_QEMU_MACHINE mps2-an385)
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
