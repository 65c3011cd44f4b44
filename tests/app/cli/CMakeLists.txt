# fslab-cli's entry point: subcommand dispatch and exit codes.
if(TARGET fslab-cli)
  fslab_add_test(cli_main_test SOURCES main_test.cpp)
endif()

# The bash completion, against this build's fslab-cli.
if(TARGET fslab-cli)
  add_test(NAME cli_completion_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/completion_test.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:fslab-cli>)
  set_tests_properties(cli_completion_test PROPERTIES TIMEOUT 120)
endif()

# Scale-out: shards (Slurm array script run locally, GNU parallel) merged = one run.
if(TARGET fslab-cli)
  add_test(NAME cli_shards_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shards_test.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:fslab-cli>)
  set_tests_properties(cli_shards_test PROPERTIES TIMEOUT 900 LABELS slow)
endif()
