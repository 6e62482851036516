# Cortex-M4F (armv7e-m, single-precision FPU, hard-float ABI), tested on
# QEMU mps2-an386. The startup code enables the FPU before main().
set(RPRIME_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
set(RPRIME_QEMU_MACHINE mps2-an386)
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
