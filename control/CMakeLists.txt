# rprime::control: the controller loop that ties the HAL to the core.
add_library(rprime_control STATIC src/loop.cpp)
add_library(rprime::control ALIAS rprime_control)
target_include_directories(rprime_control PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(rprime_control PUBLIC rprime::hal rprime::core
  PRIVATE rprime_freestanding_flags rprime_warnings)

# Host definition of rprime::panic (prints to stderr and aborts). Targets
# that are not hosted define their own.
if(NOT RPRIME_BARE_METAL)
  add_library(rprime_panic_host STATIC src/panic_host.cpp)
  add_library(rprime::panic_host ALIAS rprime_panic_host)
  target_link_libraries(rprime_panic_host PUBLIC rprime::core PRIVATE rprime_warnings)
endif()
