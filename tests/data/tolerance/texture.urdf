<?xml version="1.0"?>
<!-- Two <texture/> without a filename: in the robot-level material "steel" and in the arm's
     visual material "paint". urdfdom ignores them; urdf-rs alone refuses the file. The arm on the
     revolute joint "shoulder" (axis Y) is horizontal: 2 kg at 0.5 m.
     tests/urdf_tolerance.rs counts the lines of this file: edit with care. -->
<robot name="texture">
  <material name="steel">
    <color rgba="0.7 0.7 0.7 1"/>
    <texture/>
  </material>
  <link name="base">
    <visual>
      <geometry><box size="0.2 0.2 0.2"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="100" velocity="1"/>
  </joint>
  <link name="arm">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/>
    </inertial>
    <visual>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry><box size="1 0.05 0.05"/></geometry>
      <material name="paint">
        <color rgba="1 0 0 1"/>
        <texture/>
      </material>
    </visual>
  </link>
</robot>
