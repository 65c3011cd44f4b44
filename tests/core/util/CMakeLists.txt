fslab_add_test(sha256_test SOURCES sha256_test.cpp DEPS fslab_util)
