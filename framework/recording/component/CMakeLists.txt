# recording::Playback (a recording played into a lock-step graph) and its plugin.
ambidex_library(NAME ambidex_playback_component SHARED EXPORT_NAME playback_component
  SOURCES playback_component.cpp
  DEPS ambidex_recording ambidex_framework)
include(AmbidexPlugin)
ambidex_add_plugin(NAME ambidex_recording_plugin SOURCES plugin.cpp
  DEPS ambidex_playback_component)
