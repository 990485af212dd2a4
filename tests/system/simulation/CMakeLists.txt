# The simulation in its own OS process, commanded over DDS from the test
# (framework/runtime/testing); plus the graph's validation and its YAML/XML twins.
ambidex_test(NAME simulation_system_test SOURCES simulation_system_test.cpp
  DEPS ambidex_framework ambidex_testing TIMEOUT 60)
# The test runs `ambidex` ($AMBIDEX_EXE or bin/ambidex) and loads the simulation plugin.
add_dependencies(simulation_system_test ambidex ambidex_simulation_plugin)

# The hands over DDS, in process: grasp, lift, release, rejection of an unknown end effector.
ambidex_test(NAME simulation_hand_test SOURCES hand_system_test.cpp
  DEPS ambidex_simulation_component TIMEOUT 60)

# The planner's kitchen grasp approaches replayed with push_objects and the open-hand contact.
ambidex_test(NAME simulation_grasp_replay_test SOURCES grasp_replay_test.cpp
  DEPS ambidex_simulation ambidex_scene nlohmann_json::nlohmann_json TIMEOUT 120 SLOW)
