# fslab_pose: the rig's pose from known landmarks (seed 000, section II): refinement
# through the fisheye models, a start without a prior, and marker detection near the
# predicted pixels.
fslab_add_library(pose SOURCES pose_estimator.cpp absolute_pose.cpp marker_detector.cpp
  detect_and_refine.cpp pose_json.cpp
  DEPS fslab_io Ceres::ceres ${OpenCV_LIBS})
