fslab_add_test(synth_scene_test SOURCES scene_test.cpp DEPS fslab_synth)
fslab_add_test(synth_renderer_test SOURCES renderer_test.cpp DEPS fslab_synth ${OpenCV_LIBS})
fslab_add_test(synth_cli_test SOURCES synth_cli_test.cpp DEPS fslab_synth)
fslab_add_test(synth_walk_test SOURCES walk_test.cpp DEPS fslab_synth)
