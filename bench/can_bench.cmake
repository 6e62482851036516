find_package(Threads REQUIRED)
target_link_libraries(${name} PRIVATE rprime::socketcan rprime::can rprime::control rprime::core rprime::panic_host
  rprime::posix Threads::Threads)
