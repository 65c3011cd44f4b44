# fslab_pose: the rig's pose from known landmarks (the floor-plane rectification paper,
# section II): refinement through the fisheye models, a start without a prior, marker
# detection near the predicted pixels, and the checks that say what a solve is worth.
fslab_add_library(pose SOURCES pose_estimator.cpp pose_checks.cpp absolute_pose.cpp marker_detector.cpp
  detect_and_refine.cpp pose_json.cpp
  DEPS fslab_io Ceres::ceres ${OpenCV_LIBS})
