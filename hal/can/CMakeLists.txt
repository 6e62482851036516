# rprime::can: the CAN message set, its codec, the sensor-set assembler and
# the controller's HAL backend (can::robot). Portable and freestanding: it
# builds for Cortex-M0 too (the Cortex-M0 check test compiles every source
# with -fno-exceptions -fno-rtti).
rprime_add_library(rprime_can ALIAS can FREESTANDING
  SOURCES src/messages.cpp src/sensor_assembler.cpp src/robot.cpp
  PUBLIC rprime::hal)

if(RPRIME_BARE_METAL)
  return()
endif()

# rprime::socketcan: hal::can_port over a Linux SocketCAN raw socket.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_library(rprime_socketcan STATIC src/socketcan_port_linux.cpp)
  add_library(rprime::socketcan ALIAS rprime_socketcan)
  target_link_libraries(rprime_socketcan PUBLIC rprime::can PRIVATE rprime_warnings)
endif()

# rprime::can_dbc: renders the message set as DBC text (host only).
add_library(rprime_can_dbc STATIC src/dbc.cpp)
add_library(rprime::can_dbc ALIAS rprime_can_dbc)
target_link_libraries(rprime_can_dbc PUBLIC rprime::can PRIVATE rprime_warnings)

# rprime-can-dbc [FILE]: regenerates hal/can/rprime.dbc.
add_executable(rprime-can-dbc tools/rprime_can_dbc.cpp)
target_link_libraries(rprime-can-dbc PRIVATE rprime::can_dbc rprime_warnings)

# The checked-in DBC, for tests and tools.
set(RPRIME_CAN_DBC ${CMAKE_CURRENT_SOURCE_DIR}/rprime.dbc CACHE INTERNAL "rprime CAN DBC file")
