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
# Freestanding rules. On bare metal the full set (no exceptions, no RTTI).
# On the host RTTI stays on: the backend classes are polymorphic, and
# UBSan's vptr check in the (RTTI) tests needs their typeinfo; the
# psos_cortex_m0_freestanding test still compiles every source with
# -fno-exceptions -fno-rtti for a Cortex-M0.
if(RPRIME_BARE_METAL)
  target_link_libraries(rprime_psos PRIVATE rprime_freestanding_flags)
else()
  target_compile_options(rprime_psos PRIVATE -Wconversion -Wsign-conversion -Wdouble-promotion -fno-exceptions)
endif()
