# Cortex-M runtime (startup, vector table, semihosting, fault handlers,
# rprime::core::panic) and, on top of it, the firmware. Bare-metal builds only.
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

# rprime_cortex_m_bare_env: heap-free programs (the firmware, the probes):
# nano newlib without syscalls (so malloc cannot link), the firmware memory
# budget (ld/firmware.ld), own console output.
add_library(rprime_cortex_m_bare_runtime OBJECT src/bare_runtime.cpp src/console.cpp)
target_link_libraries(rprime_cortex_m_bare_runtime PUBLIC rprime_cortex_m_runtime
  PRIVATE rprime_warnings rprime_freestanding_flags)
add_library(rprime_cortex_m_bare_env INTERFACE)
target_link_libraries(rprime_cortex_m_bare_env INTERFACE
  rprime_cortex_m_runtime rprime_cortex_m_bare_runtime
  $<TARGET_OBJECTS:rprime_cortex_m_runtime> $<TARGET_OBJECTS:rprime_cortex_m_bare_runtime>)
target_link_options(rprime_cortex_m_bare_env INTERFACE
  --specs=nano.specs -L${RPRIME_CORTEX_M_LD_DIR} -Tfirmware.ld)
set_property(TARGET rprime_cortex_m_bare_env APPEND PROPERTY
  INTERFACE_LINK_DEPENDS ${RPRIME_CORTEX_M_LD_DIR}/firmware.ld ${RPRIME_CORTEX_M_LD_DIR}/sections.ld)

# rprime_cortex_m_program(<name> SOURCES ... [LIBS ...]): a heap-free ELF
# with a linker map (<name>.map) and a size report (<name>.size.txt,
# printed at build time) made by size-report.
find_program(RPRIME_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
function(rprime_cortex_m_program name)
  cmake_parse_arguments(P "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${P_SOURCES})
  target_link_libraries(${name} PRIVATE rprime_cortex_m_bare_env rprime_warnings rprime_freestanding_flags ${P_LIBS})
  set(map ${CMAKE_CURRENT_BINARY_DIR}/${name}.map)
  target_link_options(${name} PRIVATE -Wl,-Map=${map} -Wl,--print-memory-usage)
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${RPRIME_PYTHON3} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/size-report
            --map ${map} --elf $<TARGET_FILE:${name}> --size ${CMAKE_SIZE}
            --out ${CMAKE_CURRENT_BINARY_DIR}/${name}.size.txt
    VERBATIM)
endfunction()

add_subdirectory(probe)
add_subdirectory(firmware)
