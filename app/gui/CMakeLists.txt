# fslab: the Qt application. All widgets and work live in fslab_ui (and below it, the core);
# this is only the entry point.
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets)
# resources/fslab.qrc: the window icon (the installed icons are in cmake/Packaging.cmake).
add_executable(fslab main.cpp ${PROJECT_SOURCE_DIR}/resources/fslab.qrc)
set_target_properties(fslab PROPERTIES AUTORCC ON)
target_link_libraries(fslab PRIVATE fslab_ui Qt5::Widgets)
target_include_directories(fslab PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(fslab PRIVATE -Wall -Wextra)
install(TARGETS fslab RUNTIME DESTINATION bin)
