# rprime-sim: the simulator served as a robot (PSOS on a pty or TCP; the
# CAN server adds its transport here).
find_package(CLI11 CONFIG REQUIRED)
add_executable(rprime-sim main.cpp view_hook.cpp)
target_link_libraries(rprime-sim PRIVATE rprime::sim_psos rprime::sim_can rprime::sim_view rprime::posix CLI11::CLI11 rprime_warnings)
install(TARGETS rprime-sim RUNTIME DESTINATION bin)
