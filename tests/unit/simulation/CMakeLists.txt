ambidex_test(NAME simulation_test
  SOURCES simulator_test.cpp sensors_test.cpp scene_contact_test.cpp armar3_simulation_test.cpp
    command_gate_test.cpp watchdog_stop_test.cpp
  DEPS ambidex_simulation)
# Own binary: it replaces operator new to count allocations.
ambidex_test(NAME simulation_allocation_test SOURCES step_allocation_test.cpp
  DEPS ambidex_simulation ambidex_test_allocation_counter)

ambidex_test(NAME simulation_component_test SOURCES simulation_component_test.cpp hand_controller_test.cpp
  DEPS ambidex_simulation_component)
ambidex_test(NAME simulation_plugin_test SOURCES simulation_plugin_test.cpp DEPS ambidex_framework)
add_dependencies(simulation_plugin_test ambidex_simulation_plugin)

# The ARMAR-III open-hand contact model at the kitchen scene's grasps (reads the scene and the URDF).
ambidex_test(NAME hand_contact_test SOURCES hand_contact_test.cpp
  DEPS ambidex_simulation ambidex_scene ambidex_model)
