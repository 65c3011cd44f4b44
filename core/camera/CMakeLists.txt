# fslab_camera: the fisheye projection models and poses. Ceres is used for its Jet type
# only (the Jacobian overload of CameraModel::project).
fslab_add_library(camera SOURCES camera_model.cpp ocam_import.cpp
  DEPS fslab_util Eigen3::Eigen PRIVATE_DEPS Ceres::ceres)
