<?xml version="1.0"?>
<!-- The root "base" and "plate", welded to it, have inertia tensors no rigid body has (base:
     moments (0, 0, 1), one above the sum of the other two; plate: izz < 0). They never move.
     The arm on the revolute joint "shoulder" (axis Y) is horizontal: 2 kg at 0.5 m.
     tests/urdf_tolerance.rs counts the lines of this file: edit with care. -->
<robot name="immobile">
  <link name="base">
    <inertial>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="weld" type="fixed">
    <parent link="base"/>
    <child link="plate"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
  </joint>
  <link name="plate">
    <inertial>
      <mass value="3"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="-0.05"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="plate"/>
    <child link="arm"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="100" velocity="1"/>
  </joint>
  <link name="arm">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/>
    </inertial>
  </link>
</robot>
