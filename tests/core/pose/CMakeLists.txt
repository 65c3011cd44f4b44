fslab_add_test(pose_test SOURCES pose_test.cpp DEPS fslab_pose)
