fslab_add_test(rectification_test SOURCES rectification_test.cpp DEPS fslab_floor)
fslab_add_test(matcher_test SOURCES matcher_test.cpp DEPS fslab_floor)
