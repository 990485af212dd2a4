<!-- The simulation graph in XML: the same model as scenes/simulation.yaml (schema: docs/graphs.md). -->
<graph>
  <arg name="urdf" default="robots/armar3/armar3.urdf" description="robot URDF"/>
  <arg name="realtime_factor" default="1.0" description="simulated seconds per wall-clock second"/>
  <arg name="watchdog_s" default="0.1" description="stop the joints when no command came for this long [s]"/>
  <arg name="seed" default="1" description="seed of the encoder offsets, noise and every other draw"/>
  <external topic="robot/joint_velocity_command"/>
  <external topic="robot/hand_command"/>
  <external topic="robot/joint_state"/>
  <external topic="robot/wrench_left"/>
  <external topic="robot/wrench_right"/>
  <external topic="robot/hand_state"/>
  <external topic="sim/true_joint_state"/>
  <external topic="sim/true_objects"/>
  <external topic="clock"/>
  <process name="sim">
    <component type="simulation::Simulation" name="simulation">
      <param name="urdf" value="$(arg urdf)"/>
      <param name="realtime_factor" value="$(arg realtime_factor)"/>
      <param name="watchdog_s" value="$(arg watchdog_s)"/>
      <param name="seed" value="$(arg seed)"/>
    </component>
  </process>
</graph>
