# Cortex-M0 (armv6-m, no FPU). QEMU has no M0 machine: the tests run on the
# Cortex-M3 of mps2-an385, which executes armv6-m code unchanged.
set(RPRIME_CPU_FLAGS "-mcpu=cortex-m0 -mthumb -mfloat-abi=soft")
set(RPRIME_QEMU_MACHINE mps2-an385)
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
