# rprime-linux: the controller for an embedded Linux board (PSOS over a
# serial device, or CAN over SocketCAN). Built on the host and cross-built
# for armhf and aarch64 (toolchain/); its tests run under qemu-user there.
add_library(rprime_linux_session STATIC src/session.cpp src/options.cpp)
target_include_directories(rprime_linux_session PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rprime_linux_session
  PUBLIC rprime::control rprime::psos rprime::can rprime::core rprime::hal rprime::posix  # posix: result.hpp in the API
  PRIVATE rprime_warnings)

add_executable(rprime-linux src/main.cpp)
target_link_libraries(rprime-linux PRIVATE rprime_linux_session rprime::posix rprime::socketcan
  rprime::panic_host rprime_warnings)
