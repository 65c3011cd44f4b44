# Tests mirror the code: core/x/y.cpp is tested in tests/core/x/y_test.cpp.
# Labels: gui (needs Xvfb), peer (needs a camera peer), vm (needs qemu), slow,
# fuzz (builds tests/fuzz with clang and runs each harness briefly).
file(GLOB_RECURSE FSLAB_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*)
# tests/installer/consumer is a project of its own, built against the installed core.
list(FILTER FSLAB_TEST_DIRS EXCLUDE REGEX "/installer/consumer")
foreach(dir ${FSLAB_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
