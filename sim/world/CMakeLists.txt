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
  PUBLIC rprime::core rprime::hal rprime::control rprime::posix  # posix: result.hpp in the loaders' API
  PRIVATE tomlplusplus::tomlplusplus)
# find_world()/find_robot() look in <prefix>/share/rprime/{worlds,robots}
# of the running executable (posix::data_dir()); the build tree mirrors
# that layout (cmake/RprimeDataDir.cmake), so nothing here names the
# source tree.

include(GNUInstallDirs)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sim/worlds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rprime/worlds
  FILES_MATCHING PATTERN "*.toml" PATTERN "*.map")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sim/robots/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rprime/robots
  FILES_MATCHING PATTERN "*.toml")
