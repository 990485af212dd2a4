# The Reactive DDS component (thin adapter over ComplianceController) and its plugin.
ambidex_library(NAME ambidex_reactive_component SHARED EXPORT_NAME reactive_component
  SOURCES reactive_component.cpp
  DEPS ambidex_reactive ambidex_framework ambidex_scene)
include(AmbidexPlugin)
ambidex_add_plugin(NAME ambidex_reactive_plugin SOURCES plugin.cpp DEPS ambidex_reactive_component)
