# rprime::control: the controller loop that ties the HAL to the core.
add_library(rprime_control INTERFACE)
add_library(rprime::control ALIAS rprime_control)
target_include_directories(rprime_control INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(rprime_control INTERFACE rprime::hal rprime::core)
