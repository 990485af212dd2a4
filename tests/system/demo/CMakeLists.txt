# The end-to-end grasp: `ambidex demo` on the kitchen scenes and `ambidex launch` of the demo
# graph over four OS processes. Needs every component of the graph as a plugin.
set(demo_plugins ambidex_simulation_plugin ambidex_perception_plugin ambidex_planning_plugin
  ambidex_execution_plugin ambidex_reactive_plugin ambidex_grasp_task_plugin)
set(demo_ready TRUE)
foreach(p ${demo_plugins})
  if(NOT TARGET ${p})
    set(demo_ready FALSE)
  endif()
endforeach()
if(demo_ready AND TARGET ambidex_testing)
  ambidex_test(NAME demo_system_test SOURCES demo_system_test.cpp
    DEPS ambidex_framework ambidex_testing ambidex_test_run_tool nlohmann_json::nlohmann_json
    TIMEOUT 180)
  add_dependencies(demo_system_test ambidex ${demo_plugins})
  # Same seed, same result (lock-step): two demo runs, ~25 s.
  ambidex_test(NAME demo_lockstep_test SOURCES demo_lockstep_test.cpp
    DEPS ambidex_framework ambidex_test_run_tool nlohmann_json::nlohmann_json
    TIMEOUT 180)
  add_dependencies(demo_lockstep_test ambidex ${demo_plugins})
  # `demo --record`: two demo runs (with and without the recorder), ~5 s.
  ambidex_test(NAME demo_record_test SOURCES demo_record_test.cpp
    DEPS ambidex_framework ambidex_mcap ambidex_test_run_tool nlohmann_json::nlohmann_json
    TIMEOUT 180
    SLOW BUILD_DEPS ambidex ${demo_plugins})
  # The task's recovery from a collision stop on a post the perception does not know: three
  # demo runs, ~10 s.
  ambidex_test(NAME demo_recovery_test SOURCES recovery_system_test.cpp
    DEPS ambidex_test_run_tool nlohmann_json::nlohmann_json
    TIMEOUT 180)
  add_dependencies(demo_recovery_test ambidex ${demo_plugins})
  # Each process of the launched grasp graph SIGKILLed mid-approach: four launches, ~15 s each.
  ambidex_test(NAME launch_faults_test SOURCES launch_faults_test.cpp
    DEPS ambidex_framework ambidex_testing TIMEOUT 300
    SLOW BUILD_DEPS ambidex ${demo_plugins})
  # The demo with lossy joint states (faults::LossyJointStates): four seeds, lock-step.
  ambidex_test(NAME lossy_joint_states_test SOURCES lossy_joint_states_test.cpp
    DEPS ambidex_test_run_tool nlohmann_json::nlohmann_json TIMEOUT 300
    SLOW BUILD_DEPS ambidex ambidex_faults_plugin ${demo_plugins})
  # Soak: 300 grasps (30 simulated minutes) in one demo process, about 100 s.
  ambidex_test(NAME demo_soak_test SOURCES soak_test.cpp
    DEPS ambidex_test_run_tool nlohmann_json::nlohmann_json TIMEOUT 900
    SLOW BUILD_DEPS ambidex ${demo_plugins})
endif()
