# The `rprime` host program. Everything testable lives in the rprime_host
# library (the commands, the robot backends, files) and in rprime::experiment
# (experiment/: runs, sweeps, statistics); main.cpp only hands argv to it.
find_package(CLI11 CONFIG REQUIRED GLOBAL)
find_package(nlohmann_json 3 REQUIRED GLOBAL)
find_package(Threads REQUIRED)

add_library(rprime_host STATIC
  src/can_link.cpp
  src/cli.cpp
  src/commands/common.cpp
  src/commands/eval.cpp
  src/commands/experiment.cpp
  src/commands/export_table.cpp
  src/commands/inspect.cpp
  src/commands/run.cpp
  src/commands/teleop.cpp
  src/commands/train.cpp
  src/commands/view.cpp
  src/export_table.cpp
  src/interrupt.cpp
  src/live_view.cpp
  src/outputs.cpp
  src/policy_file.cpp
  src/preflight.cpp
  src/progress.cpp
  src/psos_link.cpp
  src/replay.cpp
  src/robot_link.cpp
  src/sinks.cpp
  src/teleop.cpp)
target_include_directories(rprime_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rprime_host
  PUBLIC rprime::experiment rprime::core rprime::control rprime::hal rprime::sim rprime::psos rprime::socketcan rprime::posix rprime::panic_host rprime::store
         rprime::sim_view nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE rprime_warnings CLI11::CLI11)
target_compile_features(rprime_host PUBLIC cxx_std_20)

add_executable(rprime main.cpp)
# rprime::panic_host is an object library: link it into each executable.
target_link_libraries(rprime PRIVATE rprime_host rprime::panic_host rprime_warnings)

include(GNUInstallDirs)
install(TARGETS rprime RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/rprime)
