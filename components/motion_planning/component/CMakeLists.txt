# The MotionPlanning DDS component (thin adapter over GraspPlanningProblem) and its plugin. The
# Scene message it reads is mapped back to a scene::Scene by ambidex_scene_message
# (framework/conversions/), the mapping perception writes it with.
ambidex_library(NAME ambidex_planning_component SHARED EXPORT_NAME planning_component
  SOURCES motion_planning_component.cpp start_repair.cpp
  DEPS ambidex_planning ambidex_framework ambidex_scene ambidex_scene_message
    ambidex_collision ambidex_model)
include(AmbidexPlugin)
ambidex_add_plugin(NAME ambidex_planning_plugin SOURCES plugin.cpp
  DEPS ambidex_planning_component)
