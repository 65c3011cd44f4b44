cmake_minimum_required(VERSION 3.25)
# C is enabled because Debian's VTK is built with MPI, whose CMake targets need it.
project(fslab VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(FSLAB_BUILD_GUI "Build the Qt/VTK application" ON)
option(FSLAB_BUILD_TESTS "Build the tests" ON)
option(FSLAB_BUILD_BENCH "Build fslab-bench (Google Benchmark)" ON)
option(FSLAB_FUZZ "Build only the libFuzzer harnesses of tests/fuzz (clang; docs/fuzzing.md)" OFF)

# Sanitizers: OFF, ON (= address,undefined, as before), or a list of address, undefined,
# thread (thread alone: TSan cannot be combined with ASan). docs/performance.md, "Sanitizers".
set(FSLAB_SANITIZE OFF CACHE STRING
    "Sanitizers: OFF, ON (address,undefined) or a comma list of address, undefined, thread")
if(FSLAB_SANITIZE STREQUAL "ON" OR FSLAB_SANITIZE STREQUAL "TRUE" OR FSLAB_SANITIZE STREQUAL "1")
  set(FSLAB_SANITIZERS address undefined)
elseif(FSLAB_SANITIZE)
  string(REPLACE "," ";" FSLAB_SANITIZERS "${FSLAB_SANITIZE}")
endif()
foreach(s ${FSLAB_SANITIZERS})
  if(NOT s MATCHES "^(address|undefined|thread)$")
    message(FATAL_ERROR "FSLAB_SANITIZE: unknown sanitizer '${s}' (OFF, ON, address, undefined, thread)")
  endif()
endforeach()
if("thread" IN_LIST FSLAB_SANITIZERS AND "address" IN_LIST FSLAB_SANITIZERS)
  message(FATAL_ERROR "FSLAB_SANITIZE: thread and address cannot be combined")
endif()
if(FSLAB_SANITIZERS)
  list(JOIN FSLAB_SANITIZERS "," FSLAB_SANITIZE_FLAGS)
  add_compile_options(-fsanitize=${FSLAB_SANITIZE_FLAGS} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${FSLAB_SANITIZE_FLAGS})
  if("undefined" IN_LIST FSLAB_SANITIZERS)
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  if("thread" IN_LIST FSLAB_SANITIZERS)
    # Line numbers in the reports.
    add_compile_options(-g)
  endif()
endif()

if(FSLAB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FSLAB_FUZZ needs clang: -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # The core instrumented for coverage and checked by ASan/UBSan; the harnesses link
  # libFuzzer's main (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()

# ccache (when installed) shares identical compiles between build folders.
find_program(FSLAB_CCACHE ccache)
if(FSLAB_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${FSLAB_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${FSLAB_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(FslabHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d ccalib aruco features2d)
find_package(Ceres REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(Threads REQUIRED)

if(FSLAB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

if(FSLAB_FUZZ)
  # Core only: the libraries the harnesses link, nothing else.
  add_subdirectory(core EXCLUDE_FROM_ALL)
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(core)
if(FSLAB_BUILD_GUI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ui/CMakeLists.txt)
  add_subdirectory(ui)
endif()
add_subdirectory(app)
include(Packaging)  # the .deb: cpack -G DEB (docs/packaging.md)
if(FSLAB_BUILD_TESTS)
  add_subdirectory(tests)
endif()
