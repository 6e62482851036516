# rprime::posix: OS transports for host / embedded Linux. termios lives only
# in src/serial_port.cpp, BSD sockets only in src/socket.cpp.
add_library(rprime_posix STATIC
  src/fd_stream.cpp
  src/serial_port.cpp
  src/socket.cpp)
add_library(rprime::posix ALIAS rprime_posix)
target_include_directories(rprime_posix PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(rprime_posix PUBLIC rprime::hal PRIVATE rprime_warnings)
