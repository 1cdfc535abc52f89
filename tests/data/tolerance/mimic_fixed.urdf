<?xml version="1.0"?>
<!-- A <mimic> on the fixed joint "weld" (ignored: the hand stays welded to the arm) and a
     <mimic> on the continuous joint "follower" naming "weld" (ignored: "follower" moves on its
     own). Every joint that moves turns about Y; the shoulder rests at its lower limit 0.3 rad.
     tests/urdf_tolerance.rs counts the lines of this file: edit with care. -->
<robot name="mimic_fixed">
  <link name="base"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.3" upper="1" effort="100" velocity="1"/>
  </joint>
  <link name="arm">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="weld" type="fixed">
    <parent link="arm"/>
    <child link="hand"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <mimic joint="shoulder" multiplier="2" offset="0.1"/>
  </joint>
  <link name="hand">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="follower" type="continuous">
    <parent link="hand"/>
    <child link="finger"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <mimic joint="weld" multiplier="3"/>
  </joint>
  <link name="finger">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
</robot>
