# One way to add a library, a test or a benchmark, used by every folder.
#
# fslab_add_library(NAME SOURCES ... [DEPS ...] [PRIVATE_DEPS ...])
#   A static library fslab_NAME whose headers are included as "core/<folder>/x.h"
#   (the repository root is the include root).
# fslab_add_test(NAME SOURCES ... [DEPS ...] [LABELS ...] [TIMEOUT s] [XVFB])
#   A GoogleTest executable registered with ctest; XVFB runs it under xvfb-run.
function(fslab_add_library name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(fslab_${name} STATIC ${A_SOURCES})
  # Installed, the headers are under include/fslab (core/CMakeLists.txt).
  target_include_directories(fslab_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
  target_link_libraries(fslab_${name} PUBLIC ${A_DEPS} PRIVATE ${A_PRIVATE_DEPS})
  target_compile_options(fslab_${name} PRIVATE -Wall -Wextra -Wpedantic)
  set_target_properties(fslab_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

function(fslab_add_test name)
  cmake_parse_arguments(A "XVFB" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  # The CLI's path for tests that run it (a full build builds it; a test built alone
  # that runs the CLI needs `--target fslab-cli` too — kept out of the dependencies so
  # that one library's tests do not wait for every library).
  if(TARGET fslab-cli)
    target_compile_definitions(${name} PRIVATE FSLAB_CLI="$<TARGET_FILE:fslab-cli>")
  endif()
  target_compile_definitions(${name} PRIVATE
    FSLAB_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    FSLAB_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(A_XVFB)
    add_test(NAME ${name}
      COMMAND xvfb-run -a -s "-screen 0 1920x1080x24" $<TARGET_FILE:${name}>)
  else()
    add_test(NAME ${name} COMMAND ${name})
  endif()
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 600)
  endif()
  # Sanitized builds run several times slower (TSan ~10x): their timeouts grow with them,
  # and TSan reads the project's suppressions (tests/tsan.supp, each with its reason).
  if("thread" IN_LIST FSLAB_SANITIZERS)
    math(EXPR A_TIMEOUT "${A_TIMEOUT} * 10")
    set_tests_properties(${name} PROPERTIES ENVIRONMENT
      "TSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/tsan.supp ignore_noninstrumented_modules=1 halt_on_error=0 second_deadlock_stack=1")
  elseif(FSLAB_SANITIZERS)
    math(EXPR A_TIMEOUT "${A_TIMEOUT} * 3")
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${A_TIMEOUT})
  if(A_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${A_LABELS}")
  endif()
endfunction()
