# rprime::posix: OS transports for host / embedded Linux. termios lives only
# in src/serial_port.cpp, BSD sockets only in src/socket.cpp.
rprime_add_library(rprime_posix ALIAS posix
  SOURCES src/fd_stream.cpp src/serial_port.cpp src/socket.cpp
  PUBLIC rprime::hal)
