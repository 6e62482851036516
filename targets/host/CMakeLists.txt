# The `rprime` host program. Everything testable lives in the rprime_host
# library; main.cpp only hands argv to it.
find_package(CLI11 CONFIG REQUIRED GLOBAL)
find_package(nlohmann_json 3 REQUIRED GLOBAL)
find_package(Threads REQUIRED)

add_library(rprime_host STATIC
  src/atomic_file.cpp
  src/csv.cpp
  src/interrupt.cpp
  src/progress.cpp
  src/stats.cpp)
target_include_directories(rprime_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rprime_host
  PUBLIC rprime::core rprime::hal nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE rprime_warnings CLI11::CLI11)
target_compile_features(rprime_host PUBLIC cxx_std_20)
