# The simulation on its own: one process "sim" running simulation::Simulation on the ARMAR-III
# URDF, paced to real time (or a modest factor). Commands come in on
# robot/joint_velocity_command; encoder joint states, wrist wrenches, the clock and the truth
# (sim/...) go out. Same graph as scenes/simulation.xml (schema: docs/graphs.md).
#   ambidex graph validate scenes/simulation.yaml
#   ambidex run scenes/simulation.yaml --duration 5 --arg realtime_factor=2
# Relative paths are taken from the working directory (run from the repository root, or pass
# --arg urdf=/abs/path/armar3.urdf).
args:
  urdf: {default: robots/armar3/armar3.urdf, description: "robot URDF"}
  realtime_factor: {default: 1.0, description: "simulated seconds per wall-clock second"}
  watchdog_s: {default: 0.1, description: "stop the joints when no command came for this long [s]"}
  seed: {default: 1, description: "seed of the encoder offsets, noise and every other draw"}
# The robot's side of a graph: the commands come from outside, and the sensors and the clock are
# read there.
external: [robot/joint_velocity_command, robot/hand_command, robot/joint_state, robot/wrench_left,
  robot/wrench_right, robot/hand_state, sim/true_joint_state, sim/true_objects, clock]
processes:
  - name: sim
    components:
      - type: simulation::Simulation
        name: simulation
        parameters:
          urdf: $(arg urdf)
          realtime_factor: $(arg realtime_factor)
          watchdog_s: $(arg watchdog_s)
          seed: $(arg seed)
