# libFuzzer harnesses over every reader of a file a user can hand over (docs/fuzzing.md).
#
# Two ways in, one list below:
# - FSLAB_FUZZ=ON (a clang build folder of the core only, see fuzz.sh build): each
#   fslab_add_fuzzer builds fuzz_NAME from NAME_fuzz.cpp, instrumented, with libFuzzer's
#   main, and writes fuzz_NAME.flags (its dictionary and input size limit) for fuzz.sh.
# - The normal build: each fslab_add_fuzzer registers the ctest fuzz_NAME (label fuzz),
#   which runs the harness's regression inputs and then a fixed number of fuzzing runs with
#   a fixed seed (the same verdict every time), after fuzz_build has built the clang folder
#   in <build>/fuzz.
#
# Per harness: corpus/NAME holds the seed inputs (small, from tests/data), regressions/NAME
# the inputs of past findings, each run on every check.

set(FSLAB_FUZZ_RUNS_PERCENT 100 CACHE STRING
    "The fuzzing runs of each harness's ctest (label fuzz), in percent of its RUNS below (~20 s each here)")
set(FSLAB_FUZZ_SEED 1 CACHE STRING "libFuzzer's -seed in the fuzz label's checks")
set(FSLAB_FUZZ_BUILD_DIR ${PROJECT_BINARY_DIR}/fuzz CACHE PATH
    "The clang build folder the fuzz label builds and runs (another fuzz.sh build folder may be named)")
set(fuzz_dir ${FSLAB_FUZZ_BUILD_DIR})

if(FSLAB_FUZZ)
  # fslab_fuzz_readers: the readers outside fslab_io, compiled from the core's own
  # sources; the harnesses need none of the rest of those libraries (pipelines, Ceres),
  # which keeps the clang build of the fuzz label short.
  add_library(fslab_fuzz_support STATIC fuzz_support.cpp)
  target_include_directories(fslab_fuzz_support PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(fslab_fuzz_support PUBLIC fslab_io)
  set(core ${PROJECT_SOURCE_DIR}/core)
  add_library(fslab_fuzz_readers STATIC
    ${core}/objects/objects_params.cpp ${core}/session/session.cpp
    ${core}/calib/interop.cpp ${core}/calib/point_files.cpp ${core}/calib/file_storage.cpp
    ${core}/calib/ros_format.cpp ${core}/calib/mrcal_format.cpp ${core}/calib/orbslam3_format.cpp
    ${core}/calib/basalt_format.cpp ${core}/calib/colmap_format.cpp
    ${core}/synth/scene_json.cpp ${core}/synth/scene.cpp ${core}/synth/raycast.cpp)
  target_link_libraries(fslab_fuzz_readers PUBLIC fslab_io PRIVATE yaml-cpp)
  add_custom_target(fuzz)
else()
  add_test(NAME fuzz_build COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz.sh build ${fuzz_dir})
  set_tests_properties(fuzz_build PROPERTIES LABELS fuzz FIXTURES_SETUP fuzz_build TIMEOUT 900)
endif()

# fslab_add_fuzzer(NAME DICT file MAX_LEN bytes RUNS n [READERS])
#   RUNS: the check's fuzzing runs (scaled by FSLAB_FUZZ_RUNS_PERCENT), about 20 s of this
#   harness on the machine of docs/fuzzing.md. READERS: the harness calls a reader of
#   fslab_fuzz_readers (beyond fslab_io).
function(fslab_add_fuzzer name)
  cmake_parse_arguments(A "READERS" "DICT;MAX_LEN;RUNS" "" ${ARGN})
  if(FSLAB_FUZZ)
    add_executable(fuzz_${name} ${name}_fuzz.cpp)
    target_link_libraries(fuzz_${name} PRIVATE fslab_fuzz_support)
    if(A_READERS)
      target_link_libraries(fuzz_${name} PRIVATE fslab_fuzz_readers)
    endif()
    target_compile_options(fuzz_${name} PRIVATE -Wall -Wextra)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz fuzz_${name})
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fuzz_${name}.flags
         "-dict=${CMAKE_CURRENT_SOURCE_DIR}/dict/${A_DICT} -max_len=${A_MAX_LEN}\n")
  else()
    math(EXPR runs "${A_RUNS} * ${FSLAB_FUZZ_RUNS_PERCENT} / 100")
    add_test(NAME fuzz_${name}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz.sh check ${fuzz_dir} ${name} ${runs} ${FSLAB_FUZZ_SEED})
    set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz FIXTURES_REQUIRED fuzz_build
                         TIMEOUT 300)
  endif()
endfunction()

# JSON readers: a larger input limit than libFuzzer's 4096 bytes, or nesting depth and
# long arrays stay out of reach.
fslab_add_fuzzer(rig DICT json.dict MAX_LEN 200000 RUNS 4000)
fslab_add_fuzzer(landmarks DICT json.dict MAX_LEN 200000 RUNS 5000)
fslab_add_fuzzer(observations DICT json.dict MAX_LEN 200000 RUNS 5500)
fslab_add_fuzzer(floor_params DICT json.dict MAX_LEN 200000 RUNS 5500)
fslab_add_fuzzer(objects_params DICT json.dict MAX_LEN 200000 RUNS 4500 READERS)
fslab_add_fuzzer(session DICT json.dict MAX_LEN 200000 RUNS 3000 READERS)
fslab_add_fuzzer(scene DICT json.dict MAX_LEN 200000 RUNS 3500 READERS)
fslab_add_fuzzer(recording DICT recording.dict MAX_LEN 65536 RUNS 3000)
fslab_add_fuzzer(euroc DICT euroc.dict MAX_LEN 65536 RUNS 3000)
fslab_add_fuzzer(opencv_calib DICT filestorage.dict MAX_LEN 16384 RUNS 4500 READERS)
fslab_add_fuzzer(kalibr DICT filestorage.dict MAX_LEN 16384 RUNS 4500 READERS)
fslab_add_fuzzer(point_files DICT filestorage.dict MAX_LEN 65536 RUNS 4500 READERS)
fslab_add_fuzzer(ocam DICT ocam.dict MAX_LEN 8192 RUNS 5000 READERS)
fslab_add_fuzzer(ros DICT filestorage.dict MAX_LEN 16384 RUNS 40000 READERS)
fslab_add_fuzzer(mrcal DICT json.dict MAX_LEN 65536 RUNS 70000 READERS)
# RUNS of the three below: their checks took 19, 13 and 17 s here (2026-12-25, seed 1).
fslab_add_fuzzer(orbslam3 DICT filestorage.dict MAX_LEN 16384 RUNS 40000 READERS)
fslab_add_fuzzer(basalt DICT json.dict MAX_LEN 65536 RUNS 60000 READERS)
fslab_add_fuzzer(colmap DICT colmap.dict MAX_LEN 8192 RUNS 25000 READERS)
