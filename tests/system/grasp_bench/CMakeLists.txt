# `ambidex bench grasp` on a small fixed set of generated kitchens (two of each family): the
# rates and the failure classes, never the timing. The full sweep is the benchmark.
set(grasp_bench_plugins ambidex_simulation_plugin ambidex_perception_plugin
  ambidex_planning_plugin ambidex_execution_plugin ambidex_reactive_plugin
  ambidex_grasp_task_plugin)
ambidex_test(NAME grasp_bench_system_test SOURCES grasp_bench_system_test.cpp
  DEPS ambidex_test_run_tool nlohmann_json::nlohmann_json TIMEOUT 600)
add_dependencies(grasp_bench_system_test ambidex ${grasp_bench_plugins})
