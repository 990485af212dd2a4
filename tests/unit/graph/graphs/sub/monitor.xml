<graph>
  <arg name="monitored"/>
  <process name="receiver">
    <component type="test::Listener" name="monitor">
      <remap from="in" to="$(arg monitored)"/>
    </component>
  </process>
</graph>
