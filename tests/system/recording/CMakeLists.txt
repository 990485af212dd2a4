# Recording and replay over DDS: the recorder and the player in this process, `ambidex record`
# killed mid-recording, and the recorded file read by independent MCAP and OMG IDL libraries
# under Node.js (tests/interop/mcap).
ambidex_test(NAME recording_system_test SOURCES recording_test.cpp
  DEPS ambidex_recording ambidex_framework ambidex_testing nlohmann_json::nlohmann_json TIMEOUT 180)
add_dependencies(recording_system_test ambidex)
# A recorded demo's inputs replayed into the planning, execution, reactive and task components
# (scenes/grasp_replay.yaml), lock-step: one demo run and one replay, ~5 s.
ambidex_test(NAME replay_determinism_test SOURCES replay_determinism_test.cpp
  DEPS ambidex_playback_component ambidex_recording ambidex_framework ambidex_test_run_tool
  nlohmann_json::nlohmann_json TIMEOUT 180)
add_dependencies(replay_determinism_test ambidex ambidex_recording_plugin ambidex_planning_plugin
  ambidex_execution_plugin ambidex_reactive_plugin ambidex_grasp_task_plugin
  ambidex_simulation_plugin ambidex_perception_plugin)
