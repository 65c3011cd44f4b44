# The Debian package (CPack): `cpack -G DEB` in a build folder, after building fslab and
# fslab-cli, writes fslab_<version>_<arch>.deb there. docs/packaging.md says how to build
# and install it; tests/installer checks what it holds.
#
# The binaries' install rules are in app/CMakeLists.txt and app/gui/CMakeLists.txt; the
# desktop entry, the icons, the AppStream metadata and the docs are installed here.
include(GNUInstallDirs)

set(FSLAB_APP_ID io.github.fslab.Fslab)
set(FSLAB_RELEASE_DATE 2026-12-13 CACHE STRING "Date of this release (AppStream metadata)")
set(FSLAB_PACKAGE_MAINTAINER "fslab maintainers <fslab@example.org>"
    CACHE STRING "The Debian package's Maintainer field")

# Desktop entry, icons (the SVG and its PNG renders, resources/icons/render.sh),
# AppStream metadata.
set(_res ${PROJECT_SOURCE_DIR}/resources)
install(FILES ${_res}/${FSLAB_APP_ID}.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${_res}/icons/${FSLAB_APP_ID}.svg
        DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
foreach(size 48 128 256)
  install(FILES ${_res}/icons/${FSLAB_APP_ID}-${size}.png
          DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/${size}x${size}/apps
          RENAME ${FSLAB_APP_ID}.png)
endforeach()
configure_file(${_res}/${FSLAB_APP_ID}.metainfo.xml.in
               ${PROJECT_BINARY_DIR}/${FSLAB_APP_ID}.metainfo.xml @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/${FSLAB_APP_ID}.metainfo.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)

# Documentation: the README and docs/ (with the images the pages show), the licence
# (LICENSE, Apache-2.0) and Debian's machine-readable copyright file.
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/LICENSE ${_res}/copyright
        DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/fslab)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/fslab/docs
        FILES_MATCHING PATTERN "*.md" PATTERN "*.png")

# Man pages, written from the programs' own --help by help2man (resources/man/make_man.sh;
# fslab-cli's page holds every subcommand's help), and fslab-cli's bash completion.
find_program(FSLAB_HELP2MAN help2man)
if(FSLAB_HELP2MAN AND TARGET fslab-cli)
  set(_man_pages)
  set(_man_fslab-cli "fisheye stereo floor heights and 3D measurement")
  set(_man_fslab "the fisheye stereo lab, the desktop application")
  foreach(prog fslab-cli fslab)
    if(TARGET ${prog})
      add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/man/${prog}.1.gz
        COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/man
        COMMAND bash ${_res}/man/make_man.sh $<TARGET_FILE:${prog}> "${_man_${prog}}"
                ${PROJECT_BINARY_DIR}/man/${prog}.1.gz
        DEPENDS ${prog} ${_res}/man/make_man.sh
        COMMENT "Man page of ${prog}")
      list(APPEND _man_pages ${PROJECT_BINARY_DIR}/man/${prog}.1.gz)
    endif()
  endforeach()
  add_custom_target(man ALL DEPENDS ${_man_pages})
  install(FILES ${_man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "help2man not found: no man pages (installers/install-deps.sh --test installs it)")
endif()
install(FILES ${_res}/completion/fslab-cli DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
# Scale-out (docs/scale-out.md): the shard tool on PATH, the Slurm array script as an example.
install(PROGRAMS ${_res}/scale-out/fslab-shards DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS ${_res}/scale-out/fslab-array.sbatch DESTINATION ${CMAKE_INSTALL_DATADIR}/fslab/scale-out)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME fslab)
set(CPACK_PACKAGE_VENDOR fslab)
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT ${FSLAB_PACKAGE_MAINTAINER})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Fisheye stereo lab: floor heights and 3D measurement")
set(CPACK_PACKAGE_INSTALL_DIRECTORY fslab)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)

set(CPACK_DEBIAN_PACKAGE_MAINTAINER ${FSLAB_PACKAGE_MAINTAINER})
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
# Debian's long description (CPack puts the summary above it and indents it).
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
"fslab is a desktop application (fslab) and a command-line tool (fslab-cli) for
researchers working with a fisheye stereo camera rig. It captures live from
GigE/USB3 Vision (Aravis) and UVC (V4L2) cameras, estimates the rig's pose from
known landmarks, measures the height of the floor in front of a walking robot by
rectifying both fisheye images onto the floor plane, and measures objects in 3D.
A built-in demo scene with known ground truth runs without cameras.")
# The shared libraries the binaries link (Qt 5, VTK, OpenCV, Aravis, glog, SuiteSparse) become
# the Depends line through dpkg-shlibdeps (dpkg-dev). The Qt platform plugins come with
# libqt5gui5, which that line names; the window icon is a PNG, so no image plugin is needed.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)

# The app's package holds the default component only: the core's headers and static
# libraries (component dev, cmake/InstallCore.cmake) stay out of it.
set(CPACK_INSTALL_CMAKE_PROJECTS "${PROJECT_BINARY_DIR};fslab;Unspecified;/")
include(CPack)
