# Benchmarks (Google Benchmark): run on demand, they print numbers and
# assert nothing. One executable per *_bench.cpp; each area adds its file
# and lists its libraries in bench_<name>_LIBS below.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE benchmark::benchmark rprime_warnings)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${name}.cmake)   # target_link_libraries(${name} ...)
  endif()
endforeach()
