# A program outside the fslab tree, built against an installed core (check_dev.sh):
# find_package(fslab) and fslab::core are all it needs.
cmake_minimum_required(VERSION 3.25)
project(fslab_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(fslab REQUIRED)
add_executable(measure_floor measure_floor.cpp)
target_link_libraries(measure_floor PRIVATE fslab::core)
