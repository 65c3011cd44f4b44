# fslab-cli: every app/cli/cmd_*.cpp registers one subcommand.
file(GLOB FSLAB_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/cmd_*.cpp)
add_executable(fslab-cli cli/main.cpp cli/console.cpp ${FSLAB_CLI_COMMANDS})
target_link_libraries(fslab-cli PRIVATE fslab_core CLI11::CLI11)
target_include_directories(fslab-cli PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(fslab-cli PRIVATE -Wall -Wextra)
install(TARGETS fslab-cli RUNTIME DESTINATION bin)

if(FSLAB_BUILD_GUI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gui/CMakeLists.txt)
  add_subdirectory(gui)
endif()
