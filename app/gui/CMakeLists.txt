# fslab: the Qt application. All widgets and work live in fslab_ui (and below it, the core);
# this is only the entry point.
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets)
add_executable(fslab main.cpp)
target_link_libraries(fslab PRIVATE fslab_ui Qt5::Widgets)
target_include_directories(fslab PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(fslab PRIVATE FSLAB_VERSION="${PROJECT_VERSION}")
target_compile_options(fslab PRIVATE -Wall -Wextra)
install(TARGETS fslab RUNTIME DESTINATION bin)
