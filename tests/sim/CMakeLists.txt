set(sim_test_libs rprime::sim rprime_test_fakes)
rprime_add_test(sim_geometry_test LABELS sim SOURCES geometry_test.cpp LIBS ${sim_test_libs})
rprime_add_test(sim_sonar_test LABELS sim SOURCES sonar_test.cpp LIBS ${sim_test_libs})
rprime_add_test(sim_motion_test LABELS sim SOURCES motion_test.cpp LIBS ${sim_test_libs})
rprime_add_test(sim_people_test LABELS sim SOURCES people_test.cpp LIBS ${sim_test_libs})
rprime_add_test(sim_loader_test LABELS sim SOURCES loader_test.cpp LIBS ${sim_test_libs})
rprime_add_test(sim_hal_test LABELS sim SOURCES sim_hal_test.cpp LIBS ${sim_test_libs})
target_compile_definitions(sim_loader_test PRIVATE RPRIME_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
# Replaces global operator new to count allocations: its own executable.
rprime_add_test(sim_no_alloc_test LABELS sim SOURCES no_alloc_test.cpp LIBS ${sim_test_libs})
# The real controller loop over sim_hal.
rprime_add_test(sim_control_loop_test LABELS sim SOURCES control_loop_test.cpp
  LIBS ${sim_test_libs} rprime::control rprime::core rprime::panic_host)
rprime_add_test(sim_fuzz_test LABELS sim SOURCES fuzz_test.cpp LIBS ${sim_test_libs})
target_compile_definitions(sim_fuzz_test PRIVATE RPRIME_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
# The safety reflex in the geometry where it used to hold the robot for ever.
rprime_add_test(sim_reflex_deadlock_test LABELS sim control SOURCES reflex_deadlock_test.cpp
  LIBS ${sim_test_libs} rprime::control rprime::panic_host)

# rprime-sim's command line: --duration outside 0..2000000 s (it wrapped at
# 2^32 ms: 4294967.296, 1e16 and inf exited at once, -1 and nan ran for
# ever), usage errors exit 2 like its other checks, and a world the robot
# fits nowhere is refused by name.
if(TARGET rprime-sim)
  set(expect ${PROJECT_SOURCE_DIR}/toolchain/expect-status)
  set(n 0)
  foreach(d 4294967.296 1e16 inf -1 nan)
    math(EXPR n "${n} + 1")
    add_test(NAME sim_app_duration_range_${n}
      COMMAND ${expect} 2 --output-contains "from 0 to 2000000" -- $<TARGET_FILE:rprime-sim> --duration=${d})
    set_tests_properties(sim_app_duration_range_${n} PROPERTIES LABELS sim TIMEOUT 10)
  endforeach()
  add_test(NAME sim_app_usage_exit_2
    COMMAND ${expect} 2 --output-contains "--no-such-flag" -- $<TARGET_FILE:rprime-sim> --no-such-flag)
  add_test(NAME sim_app_refuses_unplaceable_world
    COMMAND ${expect} 1 --output-contains "no free start pose" --
            $<TARGET_FILE:rprime-sim> --world ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny_room.toml --tcp 127.0.0.1:0)
  set_tests_properties(sim_app_usage_exit_2 sim_app_refuses_unplaceable_world PROPERTIES LABELS sim TIMEOUT 10)
endif()
