#pragma once
/// @file
/// The model tests' toy robot, one URDF string.
namespace ambidex::model {

// A small arm with every joint kind: revolute about a skewed axis, continuous, prismatic, fixed.
inline constexpr const char* kToyUrdf = R"(<?xml version="1.0"?>
<robot name="toy">
  <link name="base"/>
  <link name="a"><collision><origin xyz="0 0 0.1"/><geometry><box size="0.1 0.2 0.3"/></geometry></collision></link>
  <link name="b"><inertial><origin xyz="0.1 0 0"/><mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="3"/></inertial></link>
  <link name="c"><collision><geometry><sphere radius="0.05"/></geometry></collision><collision><geometry><cylinder radius="0.02" length="0.4"/></geometry></collision></link>
  <link name="d"/>
  <link name="e"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="a"/><origin xyz="0 0 0.5" rpy="0.1 0.2 0.3"/>
    <axis xyz="1 1 0"/><limit lower="-1" upper="2" velocity="1.5" effort="10"/>
  </joint>
  <joint name="j2" type="continuous">
    <parent link="a"/><child link="b"/><origin xyz="0.3 0 0" rpy="0 1.5707963 0"/>
    <axis xyz="0 0 1"/><limit velocity="2" effort="5"/>
  </joint>
  <joint name="j3" type="prismatic">
    <parent link="b"/><child link="c"/><origin xyz="0 0.2 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="0.3" velocity="0.5" effort="100"/>
  </joint>
  <joint name="fix" type="fixed">
    <parent link="c"/><child link="d"/><origin xyz="0.05 0 0.1" rpy="0.5 0 0"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="d"/><child link="e"/><origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/><limit lower="-3" upper="3" velocity="1" effort="1"/>
  </joint>
</robot>)";

}  // namespace ambidex::model
