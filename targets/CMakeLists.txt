# The flash policy store, the firmware loop and the scripted PSOS robot
# are portable: the host and Linux tests use them too.
add_subdirectory(cortex-m/store)
if(NOT RPRIME_BARE_METAL)
  add_subdirectory(cortex-m/firmware)  # bare metal: from cortex-m/, with the images
endif()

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
