# perception::Perception on DDS: in-process with the simulation (one Runtime, a private domain),
# and against topics the test publishes itself (NaN joint states); plus its plugin and graph.
ambidex_test(NAME perception_component_test SOURCES perception_component_test.cpp
  DEPS ambidex_perception_component ambidex_simulation_component TIMEOUT 120)
ambidex_test(NAME perception_plugin_test SOURCES perception_plugin_test.cpp
  DEPS ambidex_framework TIMEOUT 60)
add_dependencies(perception_plugin_test ambidex_perception_plugin ambidex_simulation_plugin
  ambidex_planning_plugin)
