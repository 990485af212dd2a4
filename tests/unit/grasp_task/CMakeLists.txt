# The grasp task: its state machine with fake messages, the lift planner on ARMAR-III, the
# component on DDS with fake peers, and the demo report's SVG writer.
ambidex_test(NAME grasp_task_test SOURCES grasp_task_test.cpp DEPS ambidex_grasp_task)
ambidex_test(NAME grasp_task_recovery_test SOURCES grasp_task_recovery_test.cpp
  DEPS ambidex_grasp_task)
ambidex_test(NAME lift_planner_test SOURCES lift_planner_test.cpp DEPS ambidex_grasp_task)
ambidex_test(NAME head_aim_test SOURCES head_aim_test.cpp DEPS ambidex_grasp_task ambidex_model)
ambidex_test(NAME demo_report_test SOURCES report_test.cpp
  DEPS ambidex_report tinyxml2::tinyxml2 nlohmann_json::nlohmann_json)
ambidex_test(NAME demo_sweep_test SOURCES demo_sweep_test.cpp
  DEPS ambidex_report nlohmann_json::nlohmann_json)
# The MotionPlanning component's start repair on the demo's believed starts.
ambidex_test(NAME start_repair_test SOURCES start_repair_test.cpp
  DEPS ambidex_planning_component ambidex_planning ambidex_scene ambidex_collision ambidex_model)
ambidex_test(NAME grasp_task_component_test SOURCES grasp_task_component_test.cpp
  DEPS ambidex_grasp_task_component)
ambidex_test(NAME demo_cli_test SOURCES demo_cli_test.cpp DEPS ambidex_test_run_tool)
add_dependencies(demo_cli_test ambidex)
