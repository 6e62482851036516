# Shared part of the bare-metal Cortex-M toolchain files. Include it after
# setting:
#   RPRIME_CPU_FLAGS     compiler flags selecting the core and float ABI
#   RPRIME_QEMU_MACHINE  the qemu-system-arm machine the tests run on
# Tests run through toolchain/qemu-cortex-m (semihosting, under `timeout`).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_AR arm-none-eabi-ar)
set(CMAKE_RANLIB arm-none-eabi-ranlib)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "objcopy for the target")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "size for the target")
set(CMAKE_NM arm-none-eabi-nm CACHE FILEPATH "nm for the target")

# No OS to link a test program against during compiler checks.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# Extra flags go in RPRIME_EXTRA_FLAGS: -DCMAKE_CXX_FLAGS=... on the command
# line would replace these CPU flags.
set(_rprime_common "${RPRIME_CPU_FLAGS} -ffunction-sections -fdata-sections ${RPRIME_EXTRA_FLAGS}")
set(CMAKE_C_FLAGS_INIT "${_rprime_common}")
set(CMAKE_CXX_FLAGS_INIT "${_rprime_common}")
set(CMAKE_ASM_FLAGS_INIT "${_rprime_common}")
# The startup, linker script and C library specs (nano for firmware, rdimon
# for test binaries) are chosen per executable in targets/cortex-m.
set(CMAKE_EXE_LINKER_FLAGS_INIT "-nostartfiles -Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

set(RPRIME_QEMU_MACHINE "${RPRIME_QEMU_MACHINE}" CACHE STRING "qemu-system-arm machine for tests")
set(CMAKE_CROSSCOMPILING_EMULATOR
  "${CMAKE_CURRENT_LIST_DIR}/qemu-cortex-m;${RPRIME_QEMU_MACHINE}")
