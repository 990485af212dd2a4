# Recording and replay: the MCAP format library (mcap/, no DDS) and, on top of it and the
# runtime's transport, the recorder and the player of DDS topics (ambidex_recording).
add_subdirectory(mcap)
ambidex_library(NAME ambidex_recording SHARED EXPORT_NAME recording
  SOURCES channel_qos.cpp player.cpp recorded_messages.cpp recorder.cpp
  DEPS ambidex_mcap ambidex_framework
  PRIVATE_DEPS spdlog::spdlog)
add_subdirectory(component)
