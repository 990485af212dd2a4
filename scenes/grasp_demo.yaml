# The grasping demo of issue 5 (paper section VI): ARMAR-III in simulation plans a grasp of the
# scene's target with MultiEEF-RRT, executes it with visual correction and compliance, closes the
# hand and lifts the object. Same graph as scenes/grasp_demo.xml (schema: docs/graphs.md).
#   ambidex demo scenes/kitchen.yaml                      # all in one process, summary + report
#   ambidex launch scenes/grasp_demo.yaml --arg scene=scenes/kitchen_right_blocked.yaml
# Four OS processes under `ambidex launch`: simulation, perception, planning, control (execution,
# reactive layer and the task). Everything but the planner runs on the simulation's clock
# (use_sim_time), so realtime_factor sets how fast the whole demo runs.
# Two settings keep the reactive layer from stopping a correct approach: compensate_inertia (the
# hand's own inertia while the path decelerates is no external force), and a soft hand-scene
# contact (contact_stiffness 50 N/m instead of the simulation's 20000): the planner lets the
# grasping hand touch the target, and ARMAR-III's finger box reaches 6 cm past the TCP, so at the
# grasp the fingers overlap the box; with stiff contact that reads as a collision. Pass
# --arg contact_stiffness=20000 to see it. Even the soft contact presses the fingers on the box
# with about 5 N at the end of the approach, so the force deadband is 8 N (a person's 20 N push
# is still far above it). The force-rate collision test is off (collision_force_rate 0): split
# over processes, the execution's command can reach the reactive layer a sample after the joint
# state it caused, and the hand's own acceleration then reads as a force jump (60-70 N phantom
# forces were seen under load), so a collision stops the arm above 120 N here instead of 60 N.
# Relative paths are taken from the working directory (run from the repository root, or pass an
# absolute scene path; `ambidex demo` does).
args:
  scene: {default: scenes/kitchen.yaml, description: "DESIGN.md scene file"}
  seed: {default: 1, description: "seed of the simulated errors, the noise and the planner"}
  visual_correction: {default: true, description: "execute the approach with visual correction"}
  realtime_factor: {default: 4.0, description: "simulated seconds per wall-clock second"}
  contact_stiffness: {default: 50.0, description: "hand-scene contact stiffness [N/m] (see above)"}
processes:
  - name: simulation
    components:
      - type: simulation::Simulation
        name: simulation
        parameters:
          scene: $(arg scene)
          realtime_factor: $(arg realtime_factor)
          contact_stiffness: $(arg contact_stiffness)
          seed: $(arg seed)
  - name: perception
    components:
      - type: perception::Perception
        name: perception
        parameters:
          use_sim_time: true
          scene: $(arg scene)
          seed: $(arg seed)
  - name: planning
    components:
      - type: planning::MotionPlanning
        name: planning
        parameters:
          scene: $(arg scene)
  - name: control
    components:
      - type: execution::Execution
        name: execution
        parameters:
          use_sim_time: true
          scene: $(arg scene)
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
