find_package(Threads REQUIRED)
target_link_libraries(${name} PRIVATE rprime::psos rprime::posix rprime::control rprime::core rprime::panic_host Threads::Threads)
