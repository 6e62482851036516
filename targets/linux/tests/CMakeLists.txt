# Tests of rprime-linux (label `linux`): options, the session against the
# scripted PSOS robot, policy files; and the program's exit statuses. On
# the armhf/aarch64 builds they run under qemu-user.
rprime_add_test(linux_session_test LABELS linux
  SOURCES session_test.cpp
  LIBS rprime_linux_session rprime_firmware_app rprime_test_fakes rprime::panic_host)

set(expect ${PROJECT_SOURCE_DIR}/toolchain/expect-status)
add_test(NAME linux:rprime-linux-rejects-bad-options
  COMMAND ${expect} 2 --output-contains "unknown option" -- ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:rprime-linux> --frobnicate)
add_test(NAME linux:rprime-linux-reports-missing-device
  COMMAND ${expect} 1 --output-contains "/no/such/tty: no such device" --
          ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:rprime-linux> --serial /no/such/tty)
add_test(NAME linux:rprime-linux-help
  COMMAND ${expect} 0 --output-contains "usage: rprime-linux" -- ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:rprime-linux> --help)
set_tests_properties(linux:rprime-linux-rejects-bad-options linux:rprime-linux-reports-missing-device
  linux:rprime-linux-help PROPERTIES LABELS "linux")
