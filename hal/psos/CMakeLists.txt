# rprime::psos: the Pioneer PSOS client (codec, SIP decoder, connection
# state machine, HAL backend). Portable and freestanding: it also builds for
# the Cortex-M firmware. OS transports are in hal/posix.
add_library(rprime_psos STATIC
  src/packet.cpp
  src/parser.cpp
  src/sip.cpp
  src/client.cpp
  src/backend.cpp)
add_library(rprime::psos ALIAS rprime_psos)
target_include_directories(rprime_psos PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(rprime_psos PUBLIC rprime::hal PRIVATE rprime_warnings)
# Freestanding rules (cmake/RprimeWarnings.cmake: no RTTI on bare metal
# only); the Cortex-M0 check test still compiles every source with
# -fno-exceptions -fno-rtti.
target_link_libraries(rprime_psos PRIVATE rprime_freestanding_flags)
