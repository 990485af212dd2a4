# Conversions between the robotics models and the DDS messages, above both layers (they link
# Ambidex::framework for the messages and the robotics libraries for the models).
# ambidex_scene_message: the one mapping between ambidex::msgs::Scene and scene::Scene, shared by
# perception, which writes the message, and MotionPlanning, which reads it back.
ambidex_library(NAME ambidex_scene_message SHARED EXPORT_NAME scene_message
  SOURCES scene_message.cpp
  DEPS ambidex_framework ambidex_scene fmt::fmt)
