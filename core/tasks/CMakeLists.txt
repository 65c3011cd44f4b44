# fslab_tasks: the units that fslab-cli, the app and the tests all run — a floor frame, an
# objects frame, a calibration, the exports table, and loading what the app measures.
fslab_add_library(tasks
  SOURCES floor_frame.cpp objects_frame.cpp calibration.cpp exports.cpp workspace.cpp map_run.cpp
  DEPS fslab_session fslab_calib fslab_objects fslab_floor fslab_pose fslab_synth fslab_io fslab_util)
