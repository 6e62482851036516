# rprime::sim_psos: the simulator as a Pioneer 1 PSOS robot on a byte stream.
add_library(rprime_sim_psos STATIC src/psos_server.cpp)
add_library(rprime::sim_psos ALIAS rprime_sim_psos)
target_include_directories(rprime_sim_psos PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(rprime_sim_psos PUBLIC rprime::sim rprime::psos PRIVATE rprime_warnings)
