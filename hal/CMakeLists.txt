# rprime::hal: the interfaces the controller talks to (header-only, portable).
# Backends live in subfolders, each its own library:
#   psos/  the Pioneer PSOS client (portable) + posix/ transports
#   can/   the CAN message set (portable) + the SocketCAN port (Linux)
add_library(rprime_hal INTERFACE)
add_library(rprime::hal ALIAS rprime_hal)
target_include_directories(rprime_hal INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(rprime_hal INTERFACE rprime::core)

foreach(backend psos can posix)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${backend}/CMakeLists.txt)
    if(backend STREQUAL "posix" AND RPRIME_BARE_METAL)
      continue()
    endif()
    add_subdirectory(${backend})
  endif()
endforeach()
