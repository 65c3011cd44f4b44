# fslab-bench: Google Benchmark; every *_bench.cpp here. Peers (OpenCV) run in the same
# binary as what they are compared with. Not a ctest: figures go to docs/performance.md.
if(FSLAB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB FSLAB_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
  if(FSLAB_BENCH_SOURCES)
    add_executable(fslab-bench ${FSLAB_BENCH_SOURCES})
    target_link_libraries(fslab-bench PRIVATE fslab_core benchmark::benchmark_main ${OpenCV_LIBS})
    target_include_directories(fslab-bench PRIVATE ${PROJECT_SOURCE_DIR})
  endif()
endif()
