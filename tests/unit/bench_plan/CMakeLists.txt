# `ambidex bench plan` end to end (runs the built bin/ambidex; skips when it is not built).
ambidex_test(NAME bench_plan_command_test SOURCES bench_plan_command_test.cpp
  DEPS nlohmann_json::nlohmann_json ambidex_test_run_tool)
