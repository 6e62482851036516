# The simulated Pioneer 1 world, and the ways it is served to a controller:
#   world/  the 2D world, robot, sonar model, file loaders, in-process HAL
#   psos/   the simulator as a PSOS robot on a byte stream (pty/TCP)
#   can/    the simulator as a CAN robot (SocketCAN)
#   view/   the live web view and the replay of a run (HTTP + SSE)
#   app/    rprime-sim, the standalone simulator program
foreach(part world psos can view app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
