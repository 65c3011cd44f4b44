# fslab_ui: the Qt widgets of the application (image views, stereo view, 3D scene view,
# main window) and the job controller that runs core work off the GUI thread.
# VTK lives here only: no public header of this library includes a VTK header.
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets OpenGL)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel FiltersSources GUISupportQt InteractionStyle
  RenderingAnnotation RenderingCore RenderingOpenGL2 RenderingFreeType)

fslab_add_library(ui
  SOURCES
    app_setup.cpp
    calibration_jobs.cpp
    calibration_page.cpp
    calibration_settings.cpp
    calibration_views.cpp
    colormap.cpp
    floor_controller.cpp
    floor_export.cpp
    floor_params_panel.cpp
    floor_results_view.cpp
    height_map_view.cpp
    heights_panel.cpp
    image_view.cpp
    job_controller.cpp
    landmark_panel.cpp
    live_source.cpp
    live_source_dialog.cpp
    main_window.cpp
    objects_controller.cpp
    objects_export.cpp
    objects_panel.cpp
    overlays.cpp
    param_fields.cpp
    pose_controller.cpp
    profile_view.cpp
    scene_view_3d.cpp
    screenshot.cpp
    session_manager.cpp
    stereo_view.cpp
    target_area_view.cpp
    warnings_label.cpp
  DEPS fslab_tasks fslab_session fslab_objects fslab_capture fslab_calib fslab_pose fslab_floor fslab_synth fslab_io fslab_camera fslab_util Qt5::Widgets
  PRIVATE_DEPS Qt5::OpenGL ${VTK_LIBRARIES})
set_target_properties(fslab_ui PROPERTIES AUTOMOC ON)
# VTK's object factories (OpenGL2 render window, FreeType text) register through autoinit.
vtk_module_autoinit(TARGETS fslab_ui MODULES ${VTK_LIBRARIES})
