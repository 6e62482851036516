# Cortex-M runtime (startup, vector table, semihosting, fault handlers,
# rprime::panic) and, on top of it, the firmware. Bare-metal builds only.
set(RPRIME_CORTEX_M_LD_DIR ${CMAKE_CURRENT_SOURCE_DIR}/ld CACHE INTERNAL "")

# Objects, not an archive: the hooks must always be linked in.
add_library(rprime_cortex_m_runtime OBJECT src/startup.cpp src/semihosting.cpp)
target_include_directories(rprime_cortex_m_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rprime_cortex_m_runtime PUBLIC rprime::core PRIVATE rprime_warnings rprime_freestanding_flags)

add_library(rprime_cortex_m_test_runtime OBJECT src/test_runtime.cpp)
target_link_libraries(rprime_cortex_m_test_runtime PUBLIC rprime_cortex_m_runtime PRIVATE rprime_warnings)

# rprime_cortex_m_test_env: what an on-target test program links: the
# runtime, full newlib over semihosting (rdimon), the mps2 test memory map.
add_library(rprime_cortex_m_test_env INTERFACE)
target_link_libraries(rprime_cortex_m_test_env INTERFACE
  rprime_cortex_m_runtime rprime_cortex_m_test_runtime
  $<TARGET_OBJECTS:rprime_cortex_m_runtime> $<TARGET_OBJECTS:rprime_cortex_m_test_runtime>)
target_link_options(rprime_cortex_m_test_env INTERFACE
  --specs=rdimon.specs -L${RPRIME_CORTEX_M_LD_DIR} -Tmps2-test.ld)
set_property(TARGET rprime_cortex_m_test_env APPEND PROPERTY
  INTERFACE_LINK_DEPENDS ${RPRIME_CORTEX_M_LD_DIR}/mps2-test.ld ${RPRIME_CORTEX_M_LD_DIR}/sections.ld)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/firmware/CMakeLists.txt)
  add_subdirectory(firmware)
endif()
