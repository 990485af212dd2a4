<graph>
  <arg name="topic" default="counter"/>
  <process name="main">
    <component type="example::Listener" name="listener">
      <remap from="in" to="$(arg topic)"/>
    </component>
  </process>
</graph>
