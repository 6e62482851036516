# rprime::sim: the simulated world, robot, sonar model, file loaders and the
# in-process HAL backend. Host-only (double precision, std containers);
# nothing on the per-step path allocates.
find_package(tomlplusplus REQUIRED)

add_library(rprime_sim_world
  src/geometry.cpp
  src/world.cpp
  src/robot.cpp
  src/free_space.cpp
  src/simulator.cpp
  src/sim_hal.cpp
  src/toml_reader.cpp
  src/load_world.cpp
  src/load_map.cpp
  src/load_robot.cpp
  src/search.cpp
  src/spatial_grid.cpp)
add_library(rprime::sim ALIAS rprime_sim_world)
target_include_directories(rprime_sim_world PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(rprime_sim_world
  PUBLIC rprime::core rprime::hal
  PRIVATE tomlplusplus::tomlplusplus rprime_warnings)
target_compile_features(rprime_sim_world PUBLIC cxx_std_20)
# find_world()/find_robot() look in the source tree first (so a build tree
# works from any directory), then beside the executable / install prefix.
target_compile_definitions(rprime_sim_world PRIVATE
  RPRIME_SIM_WORLDS_DIR="${PROJECT_SOURCE_DIR}/sim/worlds"
  RPRIME_SIM_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/sim/robots")

include(GNUInstallDirs)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sim/worlds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rprime/worlds
  FILES_MATCHING PATTERN "*.toml" PATTERN "*.map")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sim/robots/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rprime/robots
  FILES_MATCHING PATTERN "*.toml")
