# The MotionPlanning DDS component (thin adapter over GraspPlanningProblem) and its plugin, and
# the one mapping between ambidex::msgs::Scene and scene::Scene (ambidex_scene_message), shared
# with perception, which writes the message this component reads.
if(TARGET ambidex_scene AND TARGET ambidex_collision AND TARGET ambidex_model)
  ambidex_library(NAME ambidex_scene_message SHARED EXPORT_NAME scene_message
    SOURCES scene_message.cpp
    DEPS ambidex_framework ambidex_scene fmt::fmt)
  ambidex_library(NAME ambidex_planning_component SHARED EXPORT_NAME planning_component
    SOURCES motion_planning_component.cpp start_repair.cpp
    DEPS ambidex_planning ambidex_framework ambidex_scene ambidex_scene_message
      ambidex_collision ambidex_model)
  include(AmbidexPlugin)
  ambidex_add_plugin(NAME ambidex_planning_plugin SOURCES plugin.cpp
    DEPS ambidex_planning_component)
endif()
