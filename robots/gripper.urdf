<?xml version="1.0"?>
<!--
  A parallel-jaw gripper on a turning wrist, the example of a <mimic> joint (robots/gripper.toml).
  The palm hangs from the world on the revolute wrist_joint (about Z). The left finger slides
  along the palm's +Y on left_finger_joint; the right finger slides on right_finger_joint, which
  mimics the left one with multiplier -1: the fingers open and close together, symmetrically.
  q_left = 0 is the jaws closed on the palm's centre line (each fingertip 5 mm from it).
  Made-up but consistent numbers: the fingers are solid aluminium boxes 10 x 10 x 60 mm
  (rho = 2700 kg/m^3, m = 0.0162 kg), the palm a 80 x 30 x 20 mm box of 0.13 kg.
-->
<robot name="gripper">
  <link name="world"/>
  <joint name="wrist_joint" type="revolute">
    <parent link="world"/>
    <child link="palm"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="5" velocity="3"/>
  </joint>
  <link name="palm">
    <inertial>
      <origin xyz="0 0 -0.01"/>
      <mass value="0.13"/>
      <!-- box 0.08 x 0.03 x 0.02: m/12 (b^2 + c^2) -->
      <inertia ixx="1.408e-5" ixy="0" ixz="0" iyy="7.367e-5" iyz="0" izz="7.908e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.01"/>
      <geometry><box size="0.03 0.08 0.02"/></geometry>
      <material name="grey"><color rgba="0.6 0.6 0.65 1"/></material>
    </visual>
  </link>
  <joint name="left_finger_joint" type="prismatic">
    <parent link="palm"/>
    <child link="left_finger"/>
    <origin xyz="0 0.005 -0.02" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.03" effort="40" velocity="0.2"/>
  </joint>
  <link name="left_finger">
    <inertial>
      <origin xyz="0 0.005 -0.03"/>
      <mass value="0.0162"/>
      <!-- box 0.01 x 0.01 x 0.06: ixx = iyy = m/12 (0.01^2 + 0.06^2), izz = m/12 (2 * 0.01^2) -->
      <inertia ixx="4.995e-6" ixy="0" ixz="0" iyy="4.995e-6" iyz="0" izz="2.7e-7"/>
    </inertial>
    <visual>
      <origin xyz="0 0.005 -0.03"/>
      <geometry><box size="0.01 0.01 0.06"/></geometry>
      <material name="blue"><color rgba="0.2 0.4 0.9 1"/></material>
    </visual>
  </link>
  <joint name="right_finger_joint" type="prismatic">
    <parent link="palm"/>
    <child link="right_finger"/>
    <origin xyz="0 -0.005 -0.02" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.03" upper="0" effort="40" velocity="0.2"/>
    <mimic joint="left_finger_joint" multiplier="-1" offset="0"/>
  </joint>
  <link name="right_finger">
    <inertial>
      <origin xyz="0 -0.005 -0.03"/>
      <mass value="0.0162"/>
      <inertia ixx="4.995e-6" ixy="0" ixz="0" iyy="4.995e-6" iyz="0" izz="2.7e-7"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.005 -0.03"/>
      <geometry><box size="0.01 0.01 0.06"/></geometry>
      <material name="blue"><color rgba="0.2 0.4 0.9 1"/></material>
    </visual>
  </link>
</robot>
