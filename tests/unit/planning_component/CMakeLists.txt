ambidex_test(NAME planning_component_test SOURCES motion_planning_component_test.cpp
  DEPS ambidex_planning_component ambidex_scene_message)
ambidex_test(NAME planning_plugin_test SOURCES planning_plugin_test.cpp DEPS ambidex_framework)
add_dependencies(planning_plugin_test ambidex_planning_plugin)
ambidex_test(NAME scene_message_test SOURCES scene_message_test.cpp DEPS ambidex_scene_message)
# The Pose message <-> Eigen conversion (framework/msgs/pose_conversion.hpp) that the scene
# message, the execution component and `ambidex demo` share.
ambidex_test(NAME pose_conversion_test SOURCES pose_conversion_test.cpp
  DEPS ambidex_framework Eigen3::Eigen)
