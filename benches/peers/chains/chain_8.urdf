<?xml version="1.0"?>
<!-- Written by benches/peers/chains.py: a serial chain of 8 revolute links (0.1 m, 1 kg each, axes alternating Y and Z). Do not edit: run the script. -->
<robot name="chain_8">
  <link name="link_0">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.003333333333" ixy="0" ixz="0" iyy="0.003333333333" iyz="0" izz="0.003333333333"/>
    </inertial>
  </link>
  <joint name="joint_1" type="revolute">
    <parent link="link_0"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_1">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_2">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_3">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_4">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_5">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_6">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_7" type="revolute">
    <parent link="link_6"/>
    <child link="link_7"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_7">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_8" type="revolute">
    <parent link="link_7"/>
    <child link="link_8"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_8">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
</robot>
