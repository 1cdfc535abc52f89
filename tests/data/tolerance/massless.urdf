<?xml version="1.0"?>
<!-- Two massless links with non-zero inertia tensors: "frame", welded to the root (it never
     moves), and "tool", welded to the end of the moving arm (it moves). A body without mass has
     no rotational inertia: both are loaded massless and add nothing to any joint's wrench.
     tests/urdf_tolerance.rs counts the lines of this file: edit with care. -->
<robot name="massless">
  <link name="base"/>
  <joint name="frame_fix" type="fixed">
    <parent link="base"/>
    <child link="frame"/>
    <origin xyz="0 0 1" rpy="0 0 0"/>
  </joint>
  <link name="frame">
    <inertial>
      <mass value="0"/>
      <inertia ixx="0.2" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.2"/>
    </inertial>
  </link>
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
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="tool_fix" type="fixed">
    <parent link="arm"/>
    <child link="tool"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0.5" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.5"/>
    </inertial>
  </link>
</robot>
