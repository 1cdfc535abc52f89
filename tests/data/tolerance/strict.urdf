<?xml version="1.0"?>
<!-- Impossible tensors on: the root "base" and "welded" (welded to it), which never move; the
     moving link "mover" and "mover_weld", welded to it (so it moves too). "good" moves and its
     tensor is physical. All joints that move turn about Y; at zero everything is horizontal.
     tests/urdf_tolerance.rs counts the lines of this file: edit with care. -->
<robot name="strict">
  <link name="base">
    <inertial>
      <mass value="5"/>
      <inertia ixx="-1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
  <joint name="base_weld" type="fixed">
    <parent link="base"/>
    <child link="welded"/>
    <origin xyz="0 0.5 0" rpy="0 0 0"/>
  </joint>
  <link name="welded">
    <inertial>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="2"/>
    </inertial>
  </link>
  <joint name="j_move" type="revolute">
    <parent link="base"/>
    <child link="mover"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="100" velocity="1"/>
  </joint>
  <link name="mover">
    <inertial>
      <origin xyz="0.4 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.3"/>
    </inertial>
  </link>
  <joint name="mover_fix" type="fixed">
    <parent link="mover"/>
    <child link="mover_weld"/>
    <origin xyz="0.6 0 0" rpy="0 0 0"/>
  </joint>
  <link name="mover_weld">
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="-0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="j_good" type="revolute">
    <parent link="mover"/>
    <child link="good"/>
    <origin xyz="0.6 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="100" velocity="1"/>
  </joint>
  <link name="good">
    <inertial>
      <origin xyz="0.3 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
  </link>
</robot>
