# Each area owns a subfolder with its own CMakeLists.txt; an area that is
# not there yet is simply not added.
add_library(rprime_test_fakes INTERFACE)
target_include_directories(rprime_test_fakes INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rprime_test_fakes INTERFACE rprime::hal)

set(rprime_test_areas core hal control sim psos can cli targets lib persist faults loop)
if(CMAKE_CROSSCOMPILING)
  # What runs on the targets (never sim or cli); the presets narrow it.
  set(RPRIME_CROSS_TEST_AREAS "core;hal;control;psos;can;targets" CACHE STRING "Test areas of a cross build")
  set(rprime_test_areas ${RPRIME_CROSS_TEST_AREAS})
endif()
foreach(area ${rprime_test_areas})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

# Cross builds: the emulator wrapper's own tests (no false passes).
if(CMAKE_CROSSCOMPILING)
  add_subdirectory(${PROJECT_SOURCE_DIR}/toolchain/tests ${CMAKE_CURRENT_BINARY_DIR}/toolchain)
endif()
