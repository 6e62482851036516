# Shared part of the embedded-Linux toolchain files. Include it after
# setting RPRIME_TRIPLE (e.g. arm-linux-gnueabihf), RPRIME_PROCESSOR and
# RPRIME_QEMU_USER (qemu-arm, qemu-aarch64). Tests run through
# toolchain/qemu-linux-user with the Debian cross sysroot /usr/<triple>.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR ${RPRIME_PROCESSOR})

set(CMAKE_C_COMPILER ${RPRIME_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${RPRIME_TRIPLE}-g++)
set(CMAKE_STRIP ${RPRIME_TRIPLE}-strip CACHE FILEPATH "strip for the target")

set(CMAKE_C_FLAGS_INIT "${RPRIME_EXTRA_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${RPRIME_EXTRA_FLAGS}")

set(CMAKE_FIND_ROOT_PATH /usr/${RPRIME_TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

set(CMAKE_CROSSCOMPILING_EMULATOR
  "${CMAKE_CURRENT_LIST_DIR}/qemu-linux-user;${RPRIME_QEMU_USER};/usr/${RPRIME_TRIPLE}")
