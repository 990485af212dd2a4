# The `ambidex` command line as a script meets it: numeric options and their ranges, `topic`
# against a live graph, `launch`'s restarts and exit codes, `record | replay | log`.
ambidex_test(NAME cli_helpers_test SOURCES number_option_test.cpp restart_backoff_test.cpp
  DEPS CLI11::CLI11 fmt::fmt)
target_include_directories(cli_helpers_test PRIVATE ${PROJECT_SOURCE_DIR})
ambidex_test(NAME cli_command_test
  SOURCES numeric_options_test.cpp topic_cli_test.cpp launch_cli_test.cpp recording_cli_test.cpp
    plugin_new_cli_test.cpp docs_snippets_test.cpp
  DEPS ambidex_framework ambidex_testing ambidex_mcap ambidex_test_run_tool fmt::fmt TIMEOUT 300)
add_dependencies(cli_command_test ambidex ambidex_example)
