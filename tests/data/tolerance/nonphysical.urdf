<?xml version="1.0"?>
<!-- Two moving links with inertia tensors no rigid body has: "arm" (moments (0, 0.3, 0): iyy
     above ixx + izz) and "hand" (izz < 0). Both joints turn about Y; at zero the chain is
     horizontal: arm 2 kg at 0.5 m from the shoulder, hand 1 kg at 0.2 m from the wrist, the
     wrist 1 m from the shoulder.
     tests/urdf_tolerance.rs counts the lines of this file: edit with care. -->
<robot name="nonphysical">
  <link name="base"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="100" velocity="10"/>
  </joint>
  <link name="arm">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.3" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="wrist" type="revolute">
    <parent link="arm"/>
    <child link="hand"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="100" velocity="10"/>
  </joint>
  <link
      name="hand">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="-0.01"/>
    </inertial>
  </link>
</robot>
