fslab_add_test(sha256_test SOURCES sha256_test.cpp DEPS fslab_util)
# A read that blocks on a FIFO fails by the timeout.
fslab_add_test(file_checks_test SOURCES file_checks_test.cpp DEPS fslab_util TIMEOUT 60)
fslab_add_test(atomic_file_test SOURCES atomic_file_test.cpp DEPS fslab_util TIMEOUT 60)
fslab_add_test(output_set_test SOURCES output_set_test.cpp DEPS fslab_util TIMEOUT 60)
# The rules through every subcommand of fslab-cli (build it too: --target fslab-cli).
fslab_add_test(output_set_cli_test SOURCES output_set_cli_test.cpp TIMEOUT 600)
