# Tests of the targets' portable parts (label `targets`): the NOR-flash
# policy store. Built for the host and every cross target.
rprime_add_test(store_test LABELS targets
  SOURCES store_test.cpp
  LIBS rprime::store rprime::core rprime::panic_host)

# rprime-linux (host and embedded-Linux builds).
if(NOT RPRIME_BARE_METAL AND TARGET rprime-linux)
  add_subdirectory(${PROJECT_SOURCE_DIR}/targets/linux/tests ${CMAKE_CURRENT_BINARY_DIR}/linux)
endif()

rprime_add_test(firmware_app_test LABELS targets
  SOURCES firmware_app_test.cpp
  LIBS rprime_firmware_app rprime_test_fakes rprime::panic_host)
