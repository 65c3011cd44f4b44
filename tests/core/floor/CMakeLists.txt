fslab_add_test(rectification_test SOURCES rectification_test.cpp DEPS fslab_floor)
fslab_add_test(matcher_test SOURCES matcher_test.cpp DEPS fslab_floor)
fslab_add_test(floor_pipeline_test SOURCES floor_pipeline_test.cpp DEPS fslab_floor fslab_synth fslab_pose LABELS slow)
fslab_add_test(floor_cli_test SOURCES floor_cli_test.cpp DEPS nlohmann_json::nlohmann_json ${OpenCV_LIBS} LABELS slow)
