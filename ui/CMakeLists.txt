# fslab_ui: the Qt widgets of the application (image views, stereo view, 3D scene view,
# main window) and the job controller that runs core work off the GUI thread.
# VTK lives here only: no public header of this library includes a VTK header.
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets OpenGL)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel FiltersSources GUISupportQt InteractionStyle
  RenderingAnnotation RenderingCore RenderingOpenGL2 RenderingFreeType)

fslab_add_library(ui
  SOURCES
    app_context.cpp
    calibration/calibration_feature.cpp
    calibration/calibration_jobs.cpp
    calibration/calibration_page.cpp
    calibration/calibration_settings.cpp
    calibration/calibration_views.cpp
    capture/capture_feature.cpp
    capture/live_source.cpp
    capture/live_source_dialog.cpp
    common/app_setup.cpp
    common/export_dialogs.cpp
    common/help_dialogs.cpp
    common/job_controller.cpp
    common/job_status.cpp
    common/message_log.cpp
    common/param_fields.cpp
    common/screenshot.cpp
    common/warnings_label.cpp
    floor/floor_controller.cpp
    floor/floor_export.cpp
    floor/floor_feature.cpp
    floor/floor_params_panel.cpp
    floor/floor_results_view.cpp
    floor/heights_panel.cpp
    main_window.cpp
    objects/objects_controller.cpp
    objects/objects_export.cpp
    objects/objects_feature.cpp
    objects/objects_panel.cpp
    pose/landmark_panel.cpp
    pose/pose_controller.cpp
    pose/pose_feature.cpp
    session/frame_bar.cpp
    session/session_manager.cpp
    views/colormap.cpp
    views/height_map_view.cpp
    views/image_view.cpp
    views/overlays.cpp
    views/profile_view.cpp
    views/ruler_tool.cpp
    views/scene_view_3d.cpp
    views/stereo_view.cpp
    views/target_area_view.cpp
  DEPS fslab_tasks fslab_session fslab_objects fslab_capture fslab_calib fslab_pose fslab_floor fslab_synth fslab_io fslab_camera fslab_util Qt5::Widgets
  PRIVATE_DEPS Qt5::OpenGL ${VTK_LIBRARIES})
set_target_properties(fslab_ui PROPERTIES AUTOMOC ON)
# Help → User guide: the docs as cmake/Packaging.cmake installs them (relative to the
# prefix), and this source tree's for a program run from its build folder.
include(GNUInstallDirs)
set_property(SOURCE common/help_dialogs.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  FSLAB_INSTALL_DOCS_DIR="${CMAKE_INSTALL_DATADIR}/doc/fslab/docs"
  FSLAB_SOURCE_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
# VTK's object factories (OpenGL2 render window, FreeType text) register through autoinit.
vtk_module_autoinit(TARGETS fslab_ui MODULES ${VTK_LIBRARIES})
