# Readers and writers of the spec's files: bad input names the key path, good input
# round-trips exactly.
fslab_add_test(io_json_reader_test SOURCES json_reader_test.cpp DEPS fslab_io)
fslab_add_test(io_rig_test SOURCES rig_test.cpp DEPS fslab_io)
fslab_add_test(io_landmarks_test SOURCES landmarks_test.cpp DEPS fslab_io)
fslab_add_test(io_floor_params_test SOURCES floor_params_test.cpp DEPS fslab_io)
fslab_add_test(io_recording_test SOURCES recording_test.cpp DEPS fslab_io)
fslab_add_test(io_image_io_test SOURCES image_io_test.cpp DEPS fslab_io)
# EuRoC folders both ways, on recordings of the project's recorder (capture), and through fslab-cli.
fslab_add_test(io_euroc_test SOURCES euroc_test.cpp DEPS fslab_io fslab_capture)
fslab_add_test(io_poses_test SOURCES poses_test.cpp DEPS fslab_io)
