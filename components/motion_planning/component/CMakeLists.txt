# The MotionPlanning DDS component (thin adapter over GraspPlanningProblem) and its plugin.
if(TARGET ambidex_scene AND TARGET ambidex_collision AND TARGET ambidex_model)
  ambidex_library(NAME ambidex_planning_component SHARED EXPORT_NAME planning_component
    SOURCES motion_planning_component.cpp
    DEPS ambidex_planning ambidex_framework ambidex_scene)
  include(AmbidexPlugin)
  ambidex_add_plugin(NAME ambidex_planning_plugin SOURCES plugin.cpp
    DEPS ambidex_planning_component)
endif()
