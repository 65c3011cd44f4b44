# fslab-cli's entry point: subcommand dispatch and exit codes.
if(TARGET fslab-cli)
  fslab_add_test(cli_main_test SOURCES main_test.cpp)
endif()
