rprime_add_test(hal_interfaces_test LABELS hal
  SOURCES interfaces_test.cpp
  LIBS rprime::hal rprime_test_fakes)
rprime_add_test(hal_robot_parts_test LABELS hal
  SOURCES robot_parts_test.cpp
  LIBS rprime::hal rprime_test_fakes)
