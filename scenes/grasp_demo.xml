<!-- The grasping demo graph in XML: the same model as scenes/grasp_demo.yaml (schema: docs/graphs.md).
     Four OS processes under `ambidex launch`: simulation, perception, planning, control.
     the open-hand contact model, push_objects, compensate_inertia, lock-step and planner_threads: see the
     comment in grasp_demo.yaml. -->
<graph security="$(arg security)">
  <arg name="scene" default="scenes/kitchen.yaml" description="scene file (docs/scene-format.md)"/>
  <arg name="seed" default="1" description="seed of the simulated errors, the noise and the planner"/>
  <arg name="visual_correction" default="true" description="execute the approach with visual correction"/>
  <arg name="realtime_factor" default="4.0" description="simulated seconds per wall-clock second"/>
  <arg name="contact_stiffness" default="20000.0" description="hand-scene contact stiffness [N/m]"/>
  <arg name="gaze" default="hand" description="head control while a path runs: hand (the neck keeps the hand marker and the target in view), or fixed"/>
  <arg name="approach_distance" default="0.05" description="the grasp path's last stretch: a straight line along the TCP's approach axis from a pre-grasp this far back [m]; 0: none"/>
  <arg name="planner_threads" default="0" description="MultiEEF-RRT threads (0: one per core); the race is decided by work, so the result is the same for any value"/>
  <arg name="control_joint_state" default="robot/joint_state" description="the joint-state topic the control process reads (a fault test puts a lossy proxy in between)"/>
  <arg name="restart" default="never" description="every process's restart policy under ambidex launch: never, or on-failure (a crashed process is started again)"/>
  <arg name="security" default="" description="DDS Security: the directory of ambidex security init (relative to this file's folder); empty: none"/>
  <external topic="task/status"/>
  <process name="simulation" restart="$(arg restart)">
    <component type="simulation::Simulation" name="simulation">
      <param name="scene" value="$(arg scene)"/>
      <param name="realtime_factor" value="$(arg realtime_factor)"/>
      <param name="contact_stiffness" value="$(arg contact_stiffness)"/>
      <param name="hand_contact" value="armar3"/>
      <param name="push_objects" value="true"/>
      <param name="seed" value="$(arg seed)"/>
    </component>
  </process>
  <process name="perception" restart="$(arg restart)">
    <component type="perception::Perception" name="perception">
      <param name="use_sim_time" value="true"/>
      <param name="scene" value="$(arg scene)"/>
      <param name="seed" value="$(arg seed)"/>
    </component>
  </process>
  <process name="planning" restart="$(arg restart)">
    <component type="planning::MotionPlanning" name="planning">
      <param name="scene" value="$(arg scene)"/>
      <param name="threads" value="$(arg planner_threads)"/>
      <param name="approach_distance" value="$(arg approach_distance)"/>
    </component>
  </process>
  <process name="control" restart="$(arg restart)">
    <component type="execution::Execution" name="execution">
      <remap from="joint_state" to="$(arg control_joint_state)"/>
      <param name="use_sim_time" value="true"/>
      <param name="scene" value="$(arg scene)"/>
      <param name="gaze" value="$(arg gaze)"/>
    </component>
    <component type="reactive::Reactive" name="reactive">
      <remap from="joint_state" to="$(arg control_joint_state)"/>
      <param name="use_sim_time" value="true"/>
      <param name="compensate_inertia" value="true"/>
      <param name="force_deadband" value="8.0"/>
      <param name="collision_force_rate" value="0.0"/>
      <param name="inertia_model" value="difference"/>
      <param name="collision_force" value="120.0"/>
      <param name="scene" value="$(arg scene)"/>
    </component>
    <component type="grasp_task::GraspTask" name="task">
      <remap from="joint_state" to="$(arg control_joint_state)"/>
      <param name="use_sim_time" value="true"/>
      <param name="scene" value="$(arg scene)"/>
      <param name="seed" value="$(arg seed)"/>
      <param name="visual_correction" value="$(arg visual_correction)"/>
    </component>
  </process>
</graph>
