# The GraspTask DDS component (thin adapter over the state machine) and its plugin.
ambidex_library(NAME ambidex_grasp_task_component SHARED EXPORT_NAME grasp_task_component
  SOURCES grasp_task_component.cpp
  DEPS ambidex_grasp_task ambidex_framework ambidex_scene)
include(AmbidexPlugin)
ambidex_add_plugin(NAME ambidex_grasp_task_plugin SOURCES plugin.cpp
  DEPS ambidex_grasp_task_component)
