<?xml version="1.0"?>
<!-- "a" and "b" mimic each other (a ring that no joint leads) and "c" mimics itself: all three
     <mimic> are ignored and the joints move on their own. Every joint turns about Y.
     tests/urdf_tolerance.rs counts the lines of this file: edit with care. -->
<robot name="mimic_ring">
  <link name="base"/>
  <joint name="a" type="continuous">
    <parent link="base"/>
    <child link="la"/>
    <axis xyz="0 1 0"/>
    <mimic joint="b" multiplier="1"/>
  </joint>
  <link name="la">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="b" type="continuous">
    <parent link="la"/>
    <child link="lb"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <mimic joint="a" multiplier="-1" offset="0.5"/>
  </joint>
  <link name="lb">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="c" type="continuous">
    <parent link="lb"/>
    <child link="lc"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <mimic joint="c" multiplier="2" offset="1"/>
  </joint>
  <link name="lc">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
</robot>
