# rprime::sim_can: the simulator as a CAN robot over any hal::can_port
# (can_robot), and on a SocketCAN interface (serve_can, Linux).
rprime_add_library(rprime_sim_can ALIAS sim_can SOURCES src/can_robot.cpp PUBLIC rprime::sim rprime::can)

if(TARGET rprime_socketcan)
  target_sources(rprime_sim_can PRIVATE src/can_serve_linux.cpp)
  target_link_libraries(rprime_sim_can PUBLIC rprime::socketcan PRIVATE rprime::posix)
endif()
