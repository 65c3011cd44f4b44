fslab_add_test(pose_test SOURCES pose_test.cpp DEPS fslab_pose)
if(TARGET fslab_synth)
  fslab_add_test(pose_mode_test SOURCES pose_mode_test.cpp DEPS fslab_pose fslab_synth)
  fslab_add_test(detect_and_refine_test SOURCES detect_and_refine_test.cpp
    DEPS fslab_pose fslab_synth LABELS slow)
  fslab_add_test(pose_cli_test SOURCES pose_cli_test.cpp DEPS fslab_pose fslab_synth fslab_util
    LABELS slow)
endif()
