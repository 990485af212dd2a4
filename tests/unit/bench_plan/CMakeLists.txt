# `ambidex bench plan` end to end (runs the built bin/ambidex).
ambidex_test(NAME bench_plan_command_test SOURCES bench_plan_command_test.cpp
  DEPS nlohmann_json::nlohmann_json ambidex_test_run_tool)
# AMBIDEX_HAVE_OMPL (public on ambidex_bench) enables the --peer ompl cases.
target_compile_definitions(bench_plan_command_test PRIVATE
  $<TARGET_PROPERTY:ambidex_bench,INTERFACE_COMPILE_DEFINITIONS>)
