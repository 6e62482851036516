# rprime::posix: the OS calls of host / embedded Linux programs, and
# nothing else includes OS headers: transports (termios for serial ports in
# src/serial_port.cpp, BSD sockets in src/socket.cpp), crash-safe files
# (src/files.cpp), the keyboard terminal (src/terminal.cpp), child
# processes and the executable's path (src/process.cpp), and stop signals
# (src/signals.cpp).
rprime_add_library(rprime_posix ALIAS posix
  SOURCES src/fd_stream.cpp src/serial_port.cpp src/socket.cpp src/files.cpp src/terminal.cpp src/process.cpp
          src/signals.cpp
  PUBLIC rprime::hal)
