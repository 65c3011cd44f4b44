# The core as a library other programs build against (docs/architecture.md, "Using the
# core from another program"): `cmake --install BUILD --component dev [--prefix P]`
# installs the headers under include/fslab/ (included as "core/floor/floor_pipeline.h"),
# the static libraries, CMake's package (find_package(fslab) -> fslab::core and one
# fslab::NAME per library) and pkg-config's fslab.pc. The dev component is not in the
# app's .deb (cmake/Packaging.cmake packs the default component only).
#
# Included from core/CMakeLists.txt once FSLAB_CORE_LIBS (the libraries in dependency
# order, lowest first) and their targets exist.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(_fslab_targets)
set(_fslab_pc_libs)
foreach(lib ${FSLAB_CORE_LIBS})
  if(NOT TARGET fslab_${lib})
    continue()
  endif()
  set_target_properties(fslab_${lib} PROPERTIES EXPORT_NAME ${lib})
  target_include_directories(fslab_${lib} INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/fslab>)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/${lib}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fslab/core/${lib}
          COMPONENT dev FILES_MATCHING PATTERN "*.h")
  list(APPEND _fslab_targets fslab_${lib})
  # pkg-config links static libraries in order: the ones that use others first.
  list(PREPEND _fslab_pc_libs -lfslab_${lib})
endforeach()
set_target_properties(fslab_core PROPERTIES EXPORT_NAME core)

install(TARGETS ${_fslab_targets} fslab_core EXPORT fslabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(EXPORT fslabTargets NAMESPACE fslab:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fslab COMPONENT dev)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/fslabConfig.cmake.in
  ${PROJECT_BINARY_DIR}/fslabConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fslab)
# 0.x: a minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fslabConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fslabConfig.cmake ${PROJECT_BINARY_DIR}/fslabConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fslab COMPONENT dev)

list(JOIN _fslab_pc_libs " " FSLAB_PC_LIBS)
# The prefix relative to the .pc file, so that `cmake --install --prefix P` stays right.
file(RELATIVE_PATH FSLAB_PC_UP /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" FSLAB_PC_UP "${FSLAB_PC_UP}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/fslab.pc.in ${PROJECT_BINARY_DIR}/fslab.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/fslab.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)
