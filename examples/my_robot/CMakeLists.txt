# my_robot: a consumer of an installed rprime (the porting example).
#   cmake -S examples/my_robot -B build/my_robot -DCMAKE_PREFIX_PATH=<rprime prefix>
#   cmake --build build/my_robot && build/my_robot/my_robot
cmake_minimum_required(VERSION 3.20)
project(my_robot VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(rprime 0.1 REQUIRED COMPONENTS core hal control)

add_executable(my_robot src/main.cpp src/rover.cpp src/rover_hal.cpp src/panic.cpp)
target_include_directories(my_robot PRIVATE include)
# rprime::control brings rprime::hal and rprime::core. src/panic.cpp defines
# rprime::core::panic, so rprime::panic_host is not linked.
target_link_libraries(my_robot PRIVATE rprime::control rprime::core)
target_compile_options(my_robot PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wold-style-cast)
