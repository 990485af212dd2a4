<!-- The same graph as pipeline.yaml, including the XML twin of the sub-graph. -->
<graph>
  <arg name="rate" default="20.0" description="Talker rate in Hz"/>
  <arg name="topic" default="chatter"/>
  <include file="sub/monitor.xml">
    <arg name="monitored" value="$(arg topic)"/>
  </include>
  <process name="sender" restart="on-failure" max_restarts="2">
    <component type="test::Talker" name="talker">
      <param name="rate_hz" value="$(arg rate)"/>
      <param name="label" type="string" value="talker on $(arg topic)"/>
      <param name="gains" value="[1, 2.5, -3]"/>
      <param name="names" value="[a, 'b']"/>
      <param name="verbose" value="true"/>
      <param name="count" value="42"/>
      <remap from="out" to="$(arg topic)"/>
    </component>
  </process>
  <process name="receiver">
    <component type="test::Listener" name="listener"><param name="expected" value="100"/><remap from="in" to="$(arg topic)"/></component>
  </process>
</graph>
