# Soak (docs/performance.md, "Soak"): 10 000 live pairs through fslab-cli record, fslab-cli
# floor --recording and the app's live view with recording on, each process's RSS, open
# file descriptors and threads watched from outside (soak.py). Minutes long (7 on an idle
# machine, 25 on a loaded one), so the default run skips it: FSLAB_SOAK=1 ctest -L soak.
if(NOT TARGET fslab-cli)
  return()
endif()
set(FSLAB_SOAK_ARGS --cli $<TARGET_FILE:fslab-cli> --work ${CMAKE_CURRENT_BINARY_DIR}/work)
if(TARGET fslab_ui)
  find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets Test)
  add_executable(fslab-soak-live live_view_soak.cpp)
  target_link_libraries(fslab-soak-live PRIVATE fslab_ui Qt5::Widgets Qt5::Test)
  target_include_directories(fslab-soak-live PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(fslab-soak-live PRIVATE -Wall -Wextra)
  list(APPEND FSLAB_SOAK_ARGS --live $<TARGET_FILE:fslab-soak-live>)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME soak COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/soak.py ${FSLAB_SOAK_ARGS} --unless-asked)
set_tests_properties(soak PROPERTIES LABELS soak TIMEOUT 3600 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
