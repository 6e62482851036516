# Benchmarks (Google Benchmark): run on demand, they print numbers and
# assert nothing. One executable per *_bench.cpp; each adds its libraries
# in <name>.cmake beside it.
# rprime_benches: every benchmark this tree can build (not one excluded
# for a missing optional library). CI builds it (stage 55-docs-commands),
# so a benchmark that no longer compiles or links fails CI.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
add_custom_target(rprime_benches)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE benchmark::benchmark rprime_warnings)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${name}.cmake)   # target_link_libraries(${name} ...)
  endif()
  get_target_property(excluded ${name} EXCLUDE_FROM_ALL)
  if(NOT excluded)
    add_dependencies(rprime_benches ${name})
  endif()
endforeach()
