ambidex_test(NAME reactive_test SOURCES compliance_controller_test.cpp servo_acceleration_test.cpp
  command_history_test.cpp state_pairing_test.cpp
  DEPS ambidex_reactive ambidex_simulation)
# Own binary: it replaces operator new to count allocations.
ambidex_test(NAME reactive_allocation_test SOURCES update_allocation_test.cpp
  DEPS ambidex_reactive ambidex_test_allocation_counter)

ambidex_test(NAME reactive_component_test SOURCES reactive_component_test.cpp
  DEPS ambidex_reactive_component ambidex_simulation_component)
ambidex_test(NAME reactive_plugin_test SOURCES reactive_plugin_test.cpp DEPS ambidex_framework)
add_dependencies(reactive_plugin_test ambidex_reactive_plugin)

# Issue 5's compliance experiments: Simulator + PathExecutor + ComplianceController, closed loop.
ambidex_test(NAME reactive_experiment_test SOURCES compliance_experiment_test.cpp
  DEPS ambidex_reactive ambidex_simulation ambidex_execution)
