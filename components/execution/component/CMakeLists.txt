# The Execution DDS component (thin adapter over PathExecutor) and its plugin. Joint states are
# matched by name with model::JointMap (framework/robotics/model/joint_map.hpp).
ambidex_library(NAME ambidex_execution_component SHARED EXPORT_NAME execution_component
  SOURCES execution_component.cpp
  DEPS ambidex_execution ambidex_framework ambidex_scene)
include(AmbidexPlugin)
ambidex_add_plugin(NAME ambidex_execution_plugin SOURCES plugin.cpp
  DEPS ambidex_execution_component)
