# rprime as a library: the generated version header, and the porting
# example's HAL (examples/my_robot) built from its sources against the
# in-tree libraries, checking the conversions and numbering it documents.
# Building and running the same example against an installed package is
# CI stage 60-install.
set(_ex ${PROJECT_SOURCE_DIR}/examples/my_robot)
rprime_add_test(lib_test LABELS lib
  SOURCES version_test.cpp my_robot_test.cpp ${_ex}/src/rover.cpp ${_ex}/src/rover_hal.cpp
  LIBS rprime::control rprime::core rprime::panic_host)
target_include_directories(lib_test PRIVATE ${_ex}/include)
target_compile_definitions(lib_test PRIVATE
  RPRIME_TEST_PROJECT_VERSION="${PROJECT_VERSION}"
  RPRIME_TEST_PROJECT_VERSION_MAJOR=${PROJECT_VERSION_MAJOR}
  RPRIME_TEST_PROJECT_VERSION_MINOR=${PROJECT_VERSION_MINOR}
  RPRIME_TEST_PROJECT_VERSION_PATCH=${PROJECT_VERSION_PATCH})
