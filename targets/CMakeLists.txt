# The flash policy store is portable: the host tests use it too.
add_subdirectory(cortex-m/store)

if(RPRIME_BARE_METAL)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cortex-m/CMakeLists.txt)
    add_subdirectory(cortex-m)
  endif()
else()
  foreach(t host linux)
    if(t STREQUAL "host" AND CMAKE_CROSSCOMPILING)
      continue()  # the rprime CLI is host-only; embedded Linux gets targets/linux
    endif()
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}/CMakeLists.txt)
      add_subdirectory(${t})
    endif()
  endforeach()
endif()
