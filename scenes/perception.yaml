# Simulated perception feeding the planner, in one process "vision": the simulation (the truth,
# and the robot's encoder belief), perception::Perception (the eye cameras: perceived scene and
# hand markers in the believed base frame, at frame_rate_hz with latency_s) and
# planning::MotionPlanning planning on the perceived scene from the robot's joint state.
# Same components and topics as the demo's graph; schema: docs/graphs.md.
#   ambidex graph validate scenes/perception.yaml
#   ambidex run scenes/perception.yaml --duration 5
#   ambidex topic echo perception/scene
# The scene's start must point the head at the table (the default scene does: neck_1_pitch -0.4,
# head_tilt -0.4, collision-free); scenes/kitchen.yaml starts with the head level and its cameras
# see nothing of the sideboard, so no perception/scene is ever published with it. Relative paths are taken from the working directory (the repository root).
args:
  scene: {default: tests/system/perception/kitchen_head_down.yaml, description: "scene file"}
  realtime_factor: {default: 1.0, description: "simulated seconds per wall-clock second"}
  frame_rate_hz: {default: 30.0, description: "camera frames per second"}
  latency_s: {default: 0.05, description: "perception latency [s]"}
  seed: {default: 1, description: "seed of the encoder offsets and the pixel noise"}
# Nothing in this graph moves the robot or asks for plans: commands and requests come from outside
# (a test, `ambidex topic pub`), and the other outputs are read there.
external: [robot/joint_velocity_command, robot/hand_command, robot/wrench_left, robot/wrench_right,
  robot/hand_state, perception/hand_markers, planning/plan_request, planning/plan_cancel,
  planning/plan_result]
processes:
  - name: vision
    components:
      - type: simulation::Simulation
        name: simulation
        parameters:
          scene: $(arg scene)
          realtime_factor: $(arg realtime_factor)
          seed: $(arg seed)
      - type: perception::Perception
        name: perception
        parameters:
          use_sim_time: true
          scene: $(arg scene)
          frame_rate_hz: $(arg frame_rate_hz)
          latency_s: $(arg latency_s)
          seed: $(arg seed)
      - type: planning::MotionPlanning
        name: planner
        parameters:
          use_sim_time: true
          scene: $(arg scene)
