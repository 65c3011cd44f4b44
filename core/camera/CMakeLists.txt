# fslab_camera: the fisheye projection models and poses.
fslab_add_library(camera SOURCES camera_model.cpp DEPS fslab_util Eigen3::Eigen)
