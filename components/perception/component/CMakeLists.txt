# The Perception DDS component (thin adapter over StereoHead / SceneLocalizer /
# HandMarkerTracker) and its plugin. The Scene message is filled by ambidex_scene_message
# (framework/conversions/), the mapping MotionPlanning reads it back with.
ambidex_library(NAME ambidex_perception_component SHARED EXPORT_NAME perception_component
  SOURCES perception_component.cpp
  DEPS ambidex_perception ambidex_framework ambidex_scene ambidex_scene_message)
include(AmbidexPlugin)
ambidex_add_plugin(NAME ambidex_perception_plugin SOURCES plugin.cpp
  DEPS ambidex_perception_component)
