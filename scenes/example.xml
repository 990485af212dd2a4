<!-- The example graph in XML: the same model as scenes/example.yaml (schema: docs/graphs.md). -->
<graph>
  <arg name="rate" default="10.0" description="Talker publish rate in Hz"/>
  <arg name="topic" default="counter" description="the topic between talker and listener"/>
  <process name="main">
    <component type="example::Talker" name="talker">
      <param name="rate_hz" value="$(arg rate)"/>
      <remap from="out" to="$(arg topic)"/>
    </component>
    <component type="example::Listener" name="listener">
      <param name="expected_rate_hz" value="$(arg rate)"/>
      <param name="report_period_s" value="1.0"/>
      <remap from="in" to="$(arg topic)"/>
    </component>
  </process>
</graph>
