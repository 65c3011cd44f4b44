# The tasks that fslab-cli, the app and the tests run: numbers against the synthetic
# scenes' truth and the ROS / OpenCV calibration data, and the CLI writing what a task
# call computes (these run fslab-cli: build it too when building one alone).
fslab_add_test(floor_frame_test SOURCES floor_frame_test.cpp DEPS fslab_tasks LABELS slow)
fslab_add_test(objects_frame_test SOURCES objects_frame_test.cpp DEPS fslab_tasks LABELS slow)
fslab_add_test(calibration_test SOURCES calibration_test.cpp DEPS fslab_tasks)
fslab_add_test(exports_test SOURCES exports_test.cpp DEPS fslab_tasks)
fslab_add_test(map_run_test SOURCES map_run_test.cpp DEPS fslab_tasks LABELS slow TIMEOUT 900)
