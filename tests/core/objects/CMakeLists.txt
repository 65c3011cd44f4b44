fslab_add_test(objects_correction_test SOURCES correction_test.cpp mixed_frame_test.cpp DEPS fslab_objects)
fslab_add_test(objects_matcher_test SOURCES row_matcher_test.cpp object_model_test.cpp objects_params_test.cpp
  DEPS fslab_objects)
fslab_add_test(objects_pipeline_test SOURCES objects_pipeline_test.cpp DEPS fslab_objects fslab_synth
  LABELS slow)
fslab_add_test(objects_cli_test SOURCES objects_cli_test.cpp DEPS fslab_objects fslab_synth LABELS slow)
