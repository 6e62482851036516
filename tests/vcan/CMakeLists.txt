# vcan tests (label `vcan`): the real SocketCAN path. Each test exits 77
# (ctest SKIP_RETURN_CODE) with the reason where the kernel has no CAN or
# vcan0 is missing; CI runs them in a VM that has both (run-in-vm,
# .ci/stages/40-vcan.sh) with RPRIME_VCAN_REQUIRED=1, so there they never
# skip. All of them share vcan0: RESOURCE_LOCK keeps them one at a time.
if(NOT TARGET rprime_socketcan OR CMAKE_CROSSCOMPILING)
  return()
endif()

add_executable(can_vcan_test vcan_test.cpp)
target_link_libraries(can_vcan_test PRIVATE rprime_catch_main ${RPRIME_CATCH2_TARGET} rprime_warnings
  rprime::socketcan rprime::can rprime::control rprime::core rprime::panic_host rprime::posix)
target_include_directories(can_vcan_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
if(TARGET rprime-sim)
  target_compile_definitions(can_vcan_test PRIVATE RPRIME_SIM_EXE="$<TARGET_FILE:rprime-sim>")
  add_dependencies(can_vcan_test rprime-sim)
endif()
catch_discover_tests(can_vcan_test
  TEST_PREFIX "can_vcan_test:"
  EXTRA_ARGS -w NoTests
  PROPERTIES LABELS vcan SKIP_RETURN_CODE 77 RESOURCE_LOCK vcan0 TIMEOUT 120)

# Interop with can-utils and python3-can (interop.py, with its own DBC
# reader rprime_dbc.py).
if(TARGET rprime-sim)
  foreach(t cansend candump badinput)
    add_test(NAME vcan_interop_${t}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/interop.py ${t}
        --sim $<TARGET_FILE:rprime-sim> --dbc ${RPRIME_CAN_DBC})
    set_tests_properties(vcan_interop_${t} PROPERTIES
      LABELS vcan SKIP_RETURN_CODE 77 RESOURCE_LOCK vcan0 TIMEOUT 120)
  endforeach()
endif()

# The host CLI on a CAN robot: rprime train/eval --can against rprime-sim --can --lockstep.
if(TARGET rprime-sim AND TARGET rprime)
  add_test(NAME vcan_cli_train
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_train.sh $<TARGET_FILE:rprime> $<TARGET_FILE:rprime-sim>)
  set_tests_properties(vcan_cli_train PROPERTIES
    LABELS vcan SKIP_RETURN_CODE 77 RESOURCE_LOCK vcan0 TIMEOUT 180)
endif()

# rprime-linux of the aarch64 build under qemu-user on a CAN robot (labels
# vcan and loop: it runs in the vcan VM of stage 40).
if(TARGET rprime-sim)
  set(RPRIME_LOOP_LINUX_AARCH64 ${PROJECT_SOURCE_DIR}/build/aarch64/targets/linux/rprime-linux
    CACHE FILEPATH "aarch64 rprime-linux the loop tests run under qemu-aarch64")
  add_test(NAME vcan_linux_aarch64_can
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/linux_can_loop.sh $<TARGET_FILE:rprime-sim> ${RPRIME_LOOP_LINUX_AARCH64})
  set_tests_properties(vcan_linux_aarch64_can PROPERTIES
    LABELS "vcan;loop" SKIP_RETURN_CODE 77 RESOURCE_LOCK vcan0 TIMEOUT 180)
endif()

# A robot made from the DBC alone (peer_robot.py, its frames packed by
# rprime_dbc.py) against rprime train
# --can: data that must never drive (a frame from a future cycle, a
# re-sent old set, impossible ranges), the heartbeat period, and Ctrl-C /
# --give-up while the link is down.
if(TARGET rprime)
  foreach(t epoch replay sigint)
    add_test(NAME vcan_peer_${t}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/peer_robot.py ${t} --rprime $<TARGET_FILE:rprime>
        --dbc ${RPRIME_CAN_DBC})
    set_tests_properties(vcan_peer_${t} PROPERTIES
      LABELS vcan SKIP_RETURN_CODE 77 RESOURCE_LOCK vcan0 TIMEOUT 120)
  endforeach()
endif()
