# fslab-bench: Google Benchmark; every *_bench.cpp here. Peers (OpenCV) run in the same
# binary as what they are compared with. Not a ctest: figures go to docs/performance.md.
if(FSLAB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB FSLAB_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
  if(FSLAB_BENCH_SOURCES)
    add_executable(fslab-bench ${FSLAB_BENCH_SOURCES})
    target_link_libraries(fslab-bench PRIVATE fslab_core benchmark::benchmark_main ${OpenCV_LIBS})
    target_include_directories(fslab-bench PRIVATE ${PROJECT_SOURCE_DIR})
    # camera_bench reads the OCamCalib sample through tests/core/camera/test_models.h.
    target_compile_definitions(fslab-bench PRIVATE FSLAB_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  endif()
endif()

# fslab-live-bench (live_floor.cpp): the floor pipeline on every pair of two GigE Vision
# fake cameras fed a stereo pair (docs/performance.md, "Capture"). The ctest runs it for
# 5 s at 640×480 on the demo floor scene (label peer; skipped without a private network
# namespace).
if(TARGET fslab_capture)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(ARAVIS_LIVE REQUIRED IMPORTED_TARGET aravis-0.8)
  add_executable(fslab-live-bench live_floor.cpp ${PROJECT_SOURCE_DIR}/tests/core/capture/peer_support.cpp)
  target_link_libraries(fslab-live-bench PRIVATE fslab_capture fslab_floor fslab_io PkgConfig::ARAVIS_LIVE ${OpenCV_LIBS})
  target_include_directories(fslab-live-bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(fslab-live-bench PRIVATE -Wall -Wextra)
  if(TARGET fslab-cli)
    add_test(NAME live_floor_peer_test
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live_floor_test.sh $<TARGET_FILE:fslab-cli> $<TARGET_FILE:fslab-live-bench>
              ${CMAKE_CURRENT_BINARY_DIR}/live_floor_test)
    set_tests_properties(live_floor_peer_test PROPERTIES LABELS peer TIMEOUT 60 SKIP_RETURN_CODE 77)
  endif()
endif()
