# The grasping demo of issue 5 (paper section VI): ARMAR-III in simulation plans a grasp of the
# scene's target with MultiEEF-RRT, executes it with visual correction and compliance, closes the
# hand and lifts the object. Same graph as scenes/grasp_demo.xml (schema: docs/graphs.md).
#   ambidex demo scenes/kitchen.yaml                      # all in one process, summary + report
#   ambidex launch scenes/grasp_demo.yaml --arg scene=scenes/kitchen_right_blocked.yaml
# Four OS processes under `ambidex launch`: simulation, perception, planning, control (execution,
# reactive layer and the task). Everything but the planner runs on the simulation's clock
# (use_sim_time), so realtime_factor sets how fast the whole demo runs.
# The simulated hands use ARMAR-III's open-hand contact model (hand_contact: armar3: the palm, the
# folded finger column and the spread thumb leave the grasp volume ahead of the TCP free, where the
# URDF's straight finger box would overlap the target at every grasp), with the simulation's stiff
# contact (contact_stiffness 20000 N/m) and push_objects on: a hand that really touches the target
# on its way in pushes it over the sideboard against friction, and the wrist feels it. The hand
# closes onto its URDF shape, so the planner-checked lift stays contact-free. compensate_inertia
# keeps the hand's own inertia while the path decelerates from reading as an external force; the
# force deadband is 8 N (a person's 20 N push is far above it). The force-rate collision test is
# off (collision_force_rate 0): split over processes, the execution's command can reach the
# reactive layer a sample after the joint state it caused, and the hand's own acceleration then
# reads as a force jump (60-70 N phantom forces were seen under load), so a collision stops the arm
# above 120 N here instead of 60 N.
# The head is active by default (gaze: hand): while a path runs the neck keeps the point between
# the hand marker and the target in view, so the final visual alignment has the marker wherever
# the target stands (`gaze: fixed` keeps the head where the task left it). A target out of view at
# the start is searched for, and a found one looked at before the plan (grasp_task::GraspTask).
# `ambidex demo` runs the graph lock-step by default (same seed, same result: the simulation steps
# only when the rest of the graph has handled the previous step and the planner has answered);
# `ambidex launch` runs it free-running. MultiEEF-RRT's race between the hands is decided by work
# (extend steps), so planner_threads does not change the chosen hand or path.
# Relative paths are taken from the working directory (run from the repository root, or pass an
# absolute scene path; `ambidex demo` does).
args:
  scene: {default: scenes/kitchen.yaml, description: "scene file (docs/scene-format.md)"}
  seed: {default: 1, description: "seed of the simulated errors, the noise and the planner"}
  visual_correction: {default: true, description: "execute the approach with visual correction"}
  realtime_factor: {default: 4.0, description: "simulated seconds per wall-clock second"}
  contact_stiffness: {default: 20000.0, description: "hand-scene contact stiffness [N/m]"}
  gaze: {default: hand, description: "head control while a path runs: hand (the neck keeps the hand marker and the target in view), or fixed"}
  approach_distance: {default: 0.05, description: "the grasp path's last stretch: a straight line along the TCP's approach axis from a pre-grasp this far back [m]; 0: none"}
  planner_threads: {default: 0, description: "MultiEEF-RRT threads (0: one per core); the race is decided by work, so the result is the same for any value"}
  control_joint_state: {default: robot/joint_state, description: "the joint-state topic the control process reads (a fault test puts a lossy proxy in between)"}
  restart: {default: never, description: "every process's restart policy under ambidex launch: never, or on-failure (a crashed process is started again)"}
  security: {default: "", description: "DDS Security: the directory of ambidex security init (relative to this file's folder); empty: none"}
security: $(arg security)
# Read outside the graph: the task's state by `ambidex demo` and whoever watches.
external: [task/status]
processes:
  - name: simulation
    restart: $(arg restart)
    components:
      - type: simulation::Simulation
        name: simulation
        parameters:
          scene: $(arg scene)
          realtime_factor: $(arg realtime_factor)
          contact_stiffness: $(arg contact_stiffness)
          hand_contact: armar3
          push_objects: true
          seed: $(arg seed)
  - name: perception
    restart: $(arg restart)
    components:
      - type: perception::Perception
        name: perception
        parameters:
          use_sim_time: true
          scene: $(arg scene)
          seed: $(arg seed)
  - name: planning
    restart: $(arg restart)
    components:
      - type: planning::MotionPlanning
        name: planning
        parameters:
          scene: $(arg scene)
          threads: $(arg planner_threads)
          approach_distance: $(arg approach_distance)
  - name: control
    restart: $(arg restart)
    components:
      - type: execution::Execution
        name: execution
        remaps: {joint_state: $(arg control_joint_state)}
        parameters:
          use_sim_time: true
          scene: $(arg scene)
          gaze: $(arg gaze)
      - type: reactive::Reactive
        name: reactive
        remaps: {joint_state: $(arg control_joint_state)}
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
        remaps: {joint_state: $(arg control_joint_state)}
        parameters:
          use_sim_time: true
          scene: $(arg scene)
          seed: $(arg seed)
          visual_correction: $(arg visual_correction)
