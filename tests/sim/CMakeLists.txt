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
