# rprime::store: NOR-flash persistence of the learned table (two CRC'd
# slots) and a RAM-backed NOR fake with a power-cut hook. Portable and
# freestanding: built for the host tests and for the Cortex-M firmware.
add_library(rprime_store STATIC src/nor_flash_fake.cpp)
add_library(rprime::store ALIAS rprime_store)
target_include_directories(rprime_store PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(rprime_store PUBLIC rprime::core PRIVATE rprime_warnings rprime_freestanding_flags)
