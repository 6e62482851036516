rprime_add_test(control_loop_test LABELS control
  SOURCES loop_test.cpp
  LIBS rprime::control rprime::panic_host rprime_test_fakes)

rprime_add_test(control_safety_reflex_test LABELS control
  SOURCES safety_reflex_test.cpp
  LIBS rprime::control rprime::panic_host rprime_test_fakes)

rprime_add_test(control_psos_loop_test LABELS control psos
  SOURCES psos_loop_test.cpp
  LIBS rprime::control rprime::psos rprime::panic_host rprime_test_fakes)

rprime_add_test(control_robot_loop_test LABELS control
  SOURCES robot_loop_test.cpp
  LIBS rprime::control rprime::panic_host rprime_test_fakes)
