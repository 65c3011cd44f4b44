# GUI tests: they need a display, so they run under Xvfb (label gui); built only with the
# GUI. Each links qt_gtest_main.cpp, which creates the QApplication GoogleTest runs in.
if(NOT TARGET fslab_ui)
  return()
endif()
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets Test)

foreach(t views/image_view common/job_controller common/latest_runner views/height_map_view views/profile_view
    common/message_log common/help_dialogs session/session_manager)
  get_filename_component(name ${t} NAME)
  fslab_add_test(${name}_test SOURCES ${t}_test.cpp qt_gtest_main.cpp
    DEPS fslab_ui Qt5::Widgets Qt5::Test XVFB LABELS gui TIMEOUT 300)
endforeach()

fslab_add_test(main_window_test SOURCES main_window_test.cpp qt_gtest_main.cpp
  DEPS fslab_ui Qt5::Widgets Qt5::Test XVFB LABELS gui TIMEOUT 600)
# The screenshot test runs the real application binary.
add_dependencies(main_window_test fslab)
target_compile_definitions(main_window_test PRIVATE FSLAB_GUI="$<TARGET_FILE:fslab>")

# The floor workflow: compares the GUI's exports with the CLI and runs the real app.
fslab_add_test(floor_gui_test SOURCES floor_gui_test.cpp qt_gtest_main.cpp
  DEPS fslab_ui Qt5::Widgets Qt5::Test XVFB LABELS gui TIMEOUT 600)
add_dependencies(floor_gui_test fslab fslab-cli)
target_compile_definitions(floor_gui_test PRIVATE FSLAB_GUI="$<TARGET_FILE:fslab>")

# Landmark picking by mouse and the pose solve in the GUI.
fslab_add_test(landmark_pick_test SOURCES landmark_pick_test.cpp qt_gtest_main.cpp
  DEPS fslab_ui Qt5::Widgets Qt5::Test XVFB LABELS gui TIMEOUT 600)

# The calibration page on real fisheye stereo pairs: detection, solve, cancel, save.
fslab_add_test(calibration_page_test SOURCES calibration_page_test.cpp qt_gtest_main.cpp
  DEPS fslab_ui Qt5::Widgets Qt5::Test XVFB LABELS gui TIMEOUT 300)

# Sessions, dropped files, recordings and live sources in the real window.
fslab_add_test(session_gui_test SOURCES session_gui_test.cpp qt_gtest_main.cpp
  DEPS fslab_ui Qt5::Widgets Qt5::Test XVFB LABELS gui TIMEOUT 600)

# Live capture in the window: the live-camera dialog and recording live frames.
fslab_add_test(live_capture_gui_test SOURCES live_capture_gui_test.cpp qt_gtest_main.cpp
  DEPS fslab_ui Qt5::Widgets Qt5::Test XVFB LABELS gui TIMEOUT 300)

# The same against real GigE Vision peers (two fake Aravis cameras in a private network
# namespace): found by the dialog, shown and recorded by the window. Its own main().
if(TARGET fslab_capture)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(ARAVIS_UI_T REQUIRED IMPORTED_TARGET aravis-0.8)
  fslab_add_test(live_capture_peer_test
    SOURCES live_capture_peer_test.cpp ${PROJECT_SOURCE_DIR}/tests/core/capture/peer_support.cpp
    DEPS fslab_ui Qt5::Widgets Qt5::Test PkgConfig::ARAVIS_UI_T XVFB LABELS gui peer TIMEOUT 300)
  target_compile_definitions(live_capture_peer_test PRIVATE ARV_FAKE_GV_CAMERA="arv-fake-gv-camera-0.8")
endif()

# The objects (Yamaguchi's chapter) controller, panel and exports on the road demo, against the CLI.
fslab_add_test(objects_gui_test SOURCES objects_gui_test.cpp qt_gtest_main.cpp
  DEPS fslab_ui Qt5::Widgets Qt5::Test XVFB LABELS gui TIMEOUT 300)
add_dependencies(objects_gui_test fslab-cli)

# The heights' sigma (map layer, profile error bars) and the amber warnings.
fslab_add_test(heights_sigma_test SOURCES heights_sigma_test.cpp qt_gtest_main.cpp
  DEPS fslab_ui Qt5::Widgets Qt5::Test XVFB LABELS gui TIMEOUT 120)

# Heights in the 3D view (surface, samples, colour bar), the ruler, the profile's truth.
fslab_add_test(heights_3d_test SOURCES heights_3d_test.cpp qt_gtest_main.cpp
  DEPS fslab_ui Qt5::Widgets Qt5::Test XVFB LABELS gui TIMEOUT 600)

# The menus, docks and toolbars against a stored listing (tests/data/ui).
fslab_add_test(menus_test SOURCES menus_test.cpp qt_gtest_main.cpp
  DEPS fslab_ui Qt5::Widgets Qt5::Test XVFB LABELS gui TIMEOUT 300)

# Screenshots of the real app against stored baselines (tests/data/screenshots).
fslab_add_test(screenshot_test SOURCES screenshot_test.cpp
  DEPS Qt5::Core ${OpenCV_LIBS} XVFB LABELS gui TIMEOUT 900)
add_dependencies(screenshot_test fslab)
target_compile_definitions(screenshot_test PRIVATE FSLAB_GUI="$<TARGET_FILE:fslab>")
