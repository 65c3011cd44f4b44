# fslab_calib: fisheye intrinsic and stereo calibration from board views (Ceres), board
# and image-circle detection, and import/export of other tools' calibration files.
fslab_add_library(calib
  SOURCES bundle.cpp init.cpp calibrate.cpp point_files.cpp file_storage.cpp board.cpp
          detect.cpp views.cpp interop.cpp report.cpp uncertainty.cpp
          ros_format.cpp mrcal_format.cpp orbslam3_format.cpp basalt_format.cpp colmap_format.cpp
  DEPS fslab_io Ceres::ceres ${OpenCV_LIBS}
  PRIVATE_DEPS yaml-cpp)
