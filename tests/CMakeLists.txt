# Each area owns a subfolder with its own CMakeLists.txt; an area that is
# not there yet is simply not added.
add_library(rprime_test_fakes INTERFACE)
target_include_directories(rprime_test_fakes INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rprime_test_fakes INTERFACE rprime::hal)

foreach(area core hal control sim psos can cli targets)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
