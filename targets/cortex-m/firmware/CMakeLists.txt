# The Cortex-M firmware (a learner on the Pioneer's serial port).
# rprime_firmware_app is the board-independent loop; four images:
#   rprime_firmware       UART0 + timers, the board image: the paper's R'
#   rprime_firmware_qemu  the same loop against the scripted PSOS robot,
#                         run by ctest on mps2-an386 (targets/cortex-m/tests)
#   rprime_firmware_roaming, rprime_firmware_roaming_qemu  the same two
#                         running the recommended learner (195 states,
#                         shielded: firmware::roaming_learner)
# Both link with the heap-free env (ld/firmware.ld: the link fails beyond
# 32 KiB flash / 8 KiB RAM) and get a map + size report.
add_library(rprime_firmware_app STATIC src/app.cpp src/scripted_robot.cpp)
target_include_directories(rprime_firmware_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rprime_firmware_app
  PUBLIC rprime::control rprime::psos rprime::store rprime::core rprime::hal
  PRIVATE rprime_warnings rprime_freestanding_flags)

# The app and the scripted robot are portable (host and Linux tests use
# them too); the images are bare-metal only.
if(RPRIME_BARE_METAL)
  # The MPS2 board drivers (UART, SysTick, watchdog, reset record), also
  # linked by the watchdog tests (targets/cortex-m/tests).
  add_library(rprime_firmware_board STATIC src/board.cpp)
  target_link_libraries(rprime_firmware_board PUBLIC rprime_firmware_app
    PRIVATE rprime_warnings rprime_freestanding_flags)
  # The runtime's headers only: its objects come with the program's env.
  target_include_directories(rprime_firmware_board
    PRIVATE $<TARGET_PROPERTY:rprime_cortex_m_runtime,INTERFACE_INCLUDE_DIRECTORIES>)
  rprime_cortex_m_program(rprime_firmware SOURCES src/main_board.cpp LIBS rprime_firmware_board)
  rprime_cortex_m_program(rprime_firmware_qemu SOURCES src/main_qemu.cpp LIBS rprime_firmware_app)
  rprime_cortex_m_program(rprime_firmware_roaming SOURCES src/main_board.cpp LIBS rprime_firmware_board)
  rprime_cortex_m_program(rprime_firmware_roaming_qemu SOURCES src/main_qemu.cpp LIBS rprime_firmware_app)
  target_compile_definitions(rprime_firmware_roaming PRIVATE RPRIME_FIRMWARE_LEARNER=roaming_learner)
  target_compile_definitions(rprime_firmware_roaming_qemu PRIVATE RPRIME_FIRMWARE_LEARNER=roaming_learner)
endif()
