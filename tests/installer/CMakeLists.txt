# The Debian package (cmake/Packaging.cmake): check_deb.sh builds it with cpack into a
# temporary folder and checks what it holds and that its binaries run from an extracted
# tree. Label `package`; it needs fslab and fslab-cli built, and dpkg-dev, file, appstream
# and desktop-file-utils (installers/install-deps.sh).
if(TARGET fslab AND TARGET fslab-cli)
  add_test(NAME installer_deb
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_deb.sh
            ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION} ${CMAKE_CPACK_COMMAND})
  set_tests_properties(installer_deb PROPERTIES LABELS package TIMEOUT 300)
endif()

# The core installed for other programs (cmake/InstallCore.cmake): check_dev.sh installs
# the dev component into a temporary prefix and builds a program against it with CMake
# and with pkg-config. Not with sanitizers (the consumer is built without them).
if(NOT FSLAB_SANITIZERS)
  add_test(NAME installer_dev
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_dev.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(installer_dev PROPERTIES LABELS package TIMEOUT 600)
endif()
