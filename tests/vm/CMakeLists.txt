# The V4L2 backend against the kernel's vivid driver inside a qemu VM (notes.md): the
# test program is built here like any test, and ctest runs it through run-vm-test.sh,
# which boots Debian's kernel with vivid and runs the program inside against
# /dev/video*. The kernel package is fetched with `apt-get download` into
# FSLAB_VM_CACHE (default: <build>/vm-cache) the first time; 77 = skipped.
if(TARGET fslab_capture)
  set(FSLAB_VM_CACHE "${PROJECT_BINARY_DIR}/vm-cache" CACHE PATH "Kernel and initramfs for the V4L2 VM test")
  add_executable(v4l2_vm_test v4l2_vm_test.cpp)
  target_link_libraries(v4l2_vm_test PRIVATE fslab_capture GTest::gtest GTest::gtest_main)
  target_include_directories(v4l2_vm_test PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(v4l2_vm_test PRIVATE -Wall -Wextra)
  add_test(NAME capture_v4l2_vm_test
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-vm-test.sh ${FSLAB_VM_CACHE} "n_devs=2 node_types=0x101,0x101"
            $<TARGET_FILE:v4l2_vm_test>)
  set_tests_properties(capture_v4l2_vm_test PROPERTIES LABELS "vm" TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()
