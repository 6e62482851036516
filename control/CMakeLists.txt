# rprime::control: the controller loop that ties the HAL to the core.
add_library(rprime_control STATIC src/loop.cpp src/safety_reflex.cpp)
add_library(rprime::control ALIAS rprime_control)
target_include_directories(rprime_control PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(rprime_control PUBLIC rprime::hal rprime::core
  PRIVATE rprime_freestanding_flags rprime_warnings)

# A hosted definition of rprime::panic (reason to stderr, then abort()):
# for host programs and for test binaries, also under newlib with
# semihosting. Firmware defines its own (stop the motors, reset).
add_library(rprime_panic_host OBJECT src/panic_host.cpp)  # objects: always linked, any order
add_library(rprime::panic_host ALIAS rprime_panic_host)
target_link_libraries(rprime_panic_host PUBLIC rprime::core PRIVATE rprime_warnings)
