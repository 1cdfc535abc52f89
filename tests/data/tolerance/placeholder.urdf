<?xml version="1.0"?>
<!-- A placeholder tensor: ixx = 3e-3 kg m^2, the other moments 0, in an inertial frame turned
     by yaw 0.7 rad. The rotor turns about the vertical (Z) axis, so gravity has no moment
     about it. tests/urdf_tolerance.rs counts the lines of this file: edit with care. -->
<robot name="placeholder">
  <link name="base"/>
  <joint name="spin" type="continuous">
    <parent link="base"/>
    <child link="rotor"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0.7"/>
      <mass value="0.5"/>
      <inertia ixx="3e-3" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
</robot>
