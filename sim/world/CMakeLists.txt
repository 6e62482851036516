# rprime::sim: the simulated world, robot, sonar model, file loaders and the
# in-process HAL backend. Host-only (double precision, std containers);
# nothing on the per-step path allocates.
find_package(tomlplusplus REQUIRED)

rprime_add_library(rprime_sim_world ALIAS sim
  SOURCES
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
    src/spatial_grid.cpp
  PUBLIC rprime::core rprime::hal
  PRIVATE tomlplusplus::tomlplusplus)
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
