# The grasp demo's planning, execution, reactive layer and task, driven by a recording of a demo
# run instead of the simulation and the perception (docs/recording.md): recording::Playback
# publishes, step by recorded step, the clock and what the simulation sent (the clock driver, in
# the simulation's place) and what the perception sent (on simulated time, in the perception's
# place: after the step's samples were handled, before the control components' timers).
# Run lock-step, the four components then send what they sent in the recorded run
# (tests/system/recording/replay_determinism_test.cpp compares them):
#   ambidex demo scenes/kitchen.yaml --record run.mcap
#   ambidex run scenes/grasp_replay.yaml --lock-step --arg recording=run.mcap \
#     --arg scene=scenes/kitchen.yaml
# The parameters below are those of scenes/grasp_demo.yaml; the arguments must be the recorded
# run's (scene, seed, visual_correction, gaze, approach_distance).
args:
  recording: {description: "the MCAP recording of a demo run (ambidex demo --record)"}
  scene: {default: scenes/kitchen.yaml, description: "the recorded run's scene file"}
  seed: {default: 1, description: "the recorded run's seed"}
  visual_correction: {default: true, description: "as in the recorded run"}
  gaze: {default: hand, description: "as in the recorded run"}
  approach_distance: {default: 0.05, description: "as in the recorded run"}
  planner_threads: {default: 0, description: "MultiEEF-RRT threads (the result does not depend on it)"}
# The playbacks publish the recorded topics (their `topics` parameters), which no port declares;
# what the simulation read and the task's state are compared outside (the determinism test).
external: [perception/scene, perception/hand_markers, robot/joint_state, robot/wrench_left,
  robot/wrench_right, robot/hand_state, robot/joint_velocity_command, robot/hand_command,
  task/status]
processes:
  - name: playback
    components:
      - type: recording::Playback
        name: playback
        parameters:
          file: $(arg recording)
          topics: [robot/joint_state, robot/wrench_left, robot/wrench_right, robot/hand_state]
          stand_in_readers: [robot/joint_velocity_command, robot/hand_command]
  - name: perception_playback
    components:
      - type: recording::Playback
        name: perception_playback
        parameters:
          file: $(arg recording)
          topics: [perception/scene, perception/hand_markers]
          publish_clock: false
          use_sim_time: true
          period_s: 0.01
  - name: planning
    components:
      - type: planning::MotionPlanning
        name: planning
        parameters:
          scene: $(arg scene)
          threads: $(arg planner_threads)
          approach_distance: $(arg approach_distance)
  - name: control
    components:
      - type: execution::Execution
        name: execution
        parameters:
          use_sim_time: true
          scene: $(arg scene)
          gaze: $(arg gaze)
      - type: reactive::Reactive
        name: reactive
        parameters:
          use_sim_time: true
          compensate_inertia: true
          force_deadband: 8.0
          collision_force_rate: 0.0
          inertia_model: difference
          collision_force: 120.0
          scene: $(arg scene)
      - type: grasp_task::GraspTask
        name: task
        parameters:
          use_sim_time: true
          scene: $(arg scene)
          seed: $(arg seed)
          visual_correction: $(arg visual_correction)
