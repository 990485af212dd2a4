# The grasp demo graph with lossy joint states between the robot and the control process: a
# faults::LossyJointStates proxy drops 10 % of the samples and holds those of a 0.3 s burst every
# 2 s back by 100 ms (docs/faults.md). `ambidex demo SCENE --graph` this file.
args:
  scene: {default: ../../../scenes/kitchen.yaml, description: "scene file"}
  seed: {default: 1, description: "seed of the simulated errors, the planner and the drops"}
  visual_correction: {default: true, description: "execute the approach with visual correction"}
  realtime_factor: {default: 4.0, description: "simulated seconds per wall-clock second"}
  drop_probability: {default: 0.1, description: "chance that a joint state is dropped"}
  delay_s: {default: 0.1, description: "how long the joint states of a burst are held [s]"}
include:
  - file: ../../../scenes/grasp_demo.yaml
    args:
      scene: $(arg scene)
      seed: $(arg seed)
      visual_correction: $(arg visual_correction)
      realtime_factor: $(arg realtime_factor)
      control_joint_state: robot/joint_state_lossy
# Read by `ambidex demo`, which keeps the last report in its summary.
external: [faults/status]
processes:
  - name: control
    components:
      - type: faults::LossyJointStates
        name: lossy_joint_states
        parameters:
          use_sim_time: true
          seed: $(arg seed)
          drop_probability: $(arg drop_probability)
          delay_s: $(arg delay_s)
