# rprime::control: the controller loop that ties the HAL to the core.
rprime_add_library(rprime_control ALIAS control FREESTANDING
  SOURCES src/loop.cpp src/safety_reflex.cpp
  PUBLIC rprime::hal rprime::core)

# A hosted definition of rprime::core::panic (reason to stderr, then abort()):
# for host programs and for test binaries, also under newlib with
# semihosting. Firmware defines its own (stop the motors, reset).
add_library(rprime_panic_host OBJECT src/panic_host.cpp)  # objects: always linked, any order
add_library(rprime::panic_host ALIAS rprime_panic_host)
target_link_libraries(rprime_panic_host PUBLIC rprime::core PRIVATE rprime_warnings)
