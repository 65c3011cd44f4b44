# The processing library: no Qt, no VTK. One library per folder, linked downward only:
#   util -> camera -> io -> synth | pose -> floor -> (objects, capture) -> session; io -> calib
#   -> tasks (what the CLI, the app and the tests run; docs/architecture.md)
add_subdirectory(util)
add_subdirectory(camera)
add_subdirectory(io)
add_subdirectory(synth)
foreach(sub pose floor objects capture calib session tasks)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

# Everything the entry points need, as one target.
add_library(fslab_core INTERFACE)
set(FSLAB_CORE_LIBS util camera io synth pose floor objects capture calib session tasks)
foreach(lib ${FSLAB_CORE_LIBS})
  if(TARGET fslab_${lib})
    target_link_libraries(fslab_core INTERFACE fslab_${lib})
  endif()
endforeach()

include(${PROJECT_SOURCE_DIR}/cmake/InstallCore.cmake)  # the core for other programs
