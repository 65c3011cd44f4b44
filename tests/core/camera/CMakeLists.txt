fslab_add_test(camera_model_test
  SOURCES camera_model_test.cpp camera_model_reference_test.cpp ocam_import_test.cpp
          model_projections_test.cpp
  DEPS fslab_camera Ceres::ceres opencv_core opencv_calib3d opencv_ccalib)
