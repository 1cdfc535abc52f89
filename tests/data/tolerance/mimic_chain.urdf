<?xml version="1.0"?>
<!-- A mimic of a mimic: j2 = 2 j1 + 0.1, j3 = -0.5 j2 + 0.3, so j3 = -j1 + 0.25. All three
     joints turn about Y; j1 rests at its lower limit 0.2 rad.
     tests/urdf_tolerance.rs counts the lines of this file: edit with care. -->
<robot name="mimic_chain">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.2" upper="1" effort="100" velocity="1"/>
  </joint>
  <link name="l1">
    <inertial>
      <origin xyz="0.4 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="j2" type="continuous">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0.8 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <mimic joint="j1" multiplier="2" offset="0.1"/>
  </joint>
  <link name="l2">
    <inertial>
      <origin xyz="0.3 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="j3" type="continuous">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0.6 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <mimic joint="j2" multiplier="-0.5" offset="0.3"/>
  </joint>
  <link name="l3">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
</robot>
