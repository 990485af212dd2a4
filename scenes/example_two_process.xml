<!-- The two-process example graph in XML: the same model as scenes/example_two_process.yaml. -->
<graph>
  <arg name="rate" default="10.0" description="Talker publish rate in Hz"/>
  <arg name="topic" default="counter" description="the topic between talker and listener"/>
  <process name="talker" restart="on-failure" max_restarts="3">
    <component type="example::Talker" name="talker">
      <param name="rate_hz" value="$(arg rate)"/>
      <remap from="out" to="$(arg topic)"/>
    </component>
  </process>
  <process name="listener">
    <component type="example::Listener" name="listener">
      <param name="expected_rate_hz" value="$(arg rate)"/>
      <remap from="in" to="$(arg topic)"/>
    </component>
  </process>
</graph>
