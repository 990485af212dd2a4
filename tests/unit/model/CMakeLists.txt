ambidex_test(NAME model_test
  SOURCES kinematic_tree_test.cpp armar3_model_test.cpp end_effector_set_test.cpp
    chain_reach_test.cpp planar_base_test.cpp
  DEPS ambidex_model tinyxml2::tinyxml2)

# Its own binary: it replaces the global operator new to count allocations.
ambidex_test(NAME model_no_allocation_test SOURCES no_allocation_test.cpp
  DEPS ambidex_model ambidex_test_allocation_counter)

# The command line as a user runs it (needs the `ambidex` executable).
ambidex_test(NAME robot_command_test SOURCES robot_command_test.cpp
  DEPS nlohmann_json::nlohmann_json ambidex_test_run_tool)
add_dependencies(robot_command_test ambidex)
