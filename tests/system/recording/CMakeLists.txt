# Recording and replay over DDS: the recorder and the player in this process, `ambidex record`
# killed mid-recording, and the recorded file read by independent MCAP and OMG IDL libraries
# under Node.js (tests/interop/mcap).
ambidex_test(NAME recording_system_test SOURCES recording_test.cpp
  DEPS ambidex_recording ambidex_framework ambidex_testing nlohmann_json::nlohmann_json TIMEOUT 180)
add_dependencies(recording_system_test ambidex)
