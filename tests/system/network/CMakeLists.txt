# The grasp graph over two hosts (network namespaces joined by a veth pair; needs root, skips
# without): across the link, and with the link cut mid-approach.
ambidex_test(NAME two_hosts_test SOURCES two_hosts_test.cpp
  DEPS ambidex_framework ambidex_testing ambidex_test_run_tool TIMEOUT 300
  SLOW BUILD_DEPS ambidex ambidex_simulation_plugin ambidex_perception_plugin
    ambidex_planning_plugin ambidex_execution_plugin ambidex_reactive_plugin
    ambidex_grasp_task_plugin)
