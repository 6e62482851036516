# rprime::sim_can: the simulator as a CAN robot over any hal::can_port
# (can_robot), and on a SocketCAN interface (serve_can, Linux).
add_library(rprime_sim_can STATIC src/can_robot.cpp)
add_library(rprime::sim_can ALIAS rprime_sim_can)
target_include_directories(rprime_sim_can PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(rprime_sim_can PUBLIC rprime::sim rprime::can PRIVATE rprime_warnings)

if(TARGET rprime_socketcan)
  target_sources(rprime_sim_can PRIVATE src/can_serve_linux.cpp)
  target_link_libraries(rprime_sim_can PUBLIC rprime::socketcan PRIVATE rprime::posix)
endif()
