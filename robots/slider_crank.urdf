<?xml version="1.0"?>
<!--
  An engine's slider-crank: crank, connecting rod and piston, for the closed-chain scenario
  robots/slider_crank.toml and the tests of tests/it/closed_chains.rs.

  The loop is cut open at the wrist pin (the rod-piston pin): this file is the tree
      world -(crank_joint, continuous)-> crank -(rod_joint, continuous)-> rod
      world -(slider_joint, prismatic)-> piston
  and the scenario's [[closures]] entry "wrist_pin" (a revolute about Z) joins the rod's tip,
  (0.2, 0, 0) in the rod frame, to the piston frame's origin.

  Frames and numbers (all our choices):
  - The mechanism moves in the world XY plane, Y up: gravity is (0, -9.81, 0) in the scenario,
    in the plane of motion. Every joint axis is +Z. The crank turns about the world origin O;
    the cylinder's line is the world X axis through O (no offset), the piston on +X.
  - The links sit in two layers as in a real engine: crank at z = 0, rod and piston at z = 0.02.
    The layers change no in-plane force or moment; they only make the out-of-plane reactions
    (statically indeterminate: the planar loop of four joints is 3 times over-constrained in
    3-D) non-trivial.
  - crank_joint: at O, rpy 0. Position theta = the crank angle from +X (the scenario drives it).
  - crank: crank radius r = 0.05 m (the crank pin at (0.05, 0, 0.02) in its frame). 1.2 kg with
    a counterweight: CoM at (-0.012, 0.004, 0). Inertia about the CoM: ixx 6e-4, iyy 1.5e-3,
    izz 1.9e-3, ixy 1e-4 kg m^2.
  - rod_joint: the crank pin. Position = the rod's angle phi from +X less theta.
  - rod: length l = 0.2 m, pin to pin along its frame's +X. 0.6 kg, CoM off the pin line at
    (0.07, 0.006, 0). Inertia about the CoM: ixx 8e-5, iyy 2.4e-3, izz 2.45e-3, ixz 2e-5.
  - slider_joint: origin (0, 0, 0.02), axis +X: its position is the wrist pin's x (m); the
    assembled range is l - r = 0.15 .. l + r = 0.25 m (limits wide of it).
  - piston: frame origin at the wrist pin. 0.4 kg, CoM at (0.008, -0.003, 0) from the pin.
    Inertia about the CoM: ixx 3e-4, iyy 3e-4, izz 4e-4 kg m^2 (it never turns).
  The closed form these numbers are checked against is in tests/it/closed_chains.rs.
-->
<robot name="slider_crank">
  <link name="world"/>

  <joint name="crank_joint" type="continuous">
    <parent link="world"/>
    <child link="crank"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="crank">
    <inertial>
      <origin xyz="-0.012 0.004 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="6e-4" ixy="1e-4" ixz="0" iyy="1.5e-3" iyz="0" izz="1.9e-3"/>
    </inertial>
    <visual>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.025 0.01"/></geometry>
      <material name="steel"><color rgba="0.6 0.6 0.65 1"/></material>
    </visual>
  </link>

  <joint name="rod_joint" type="continuous">
    <parent link="crank"/>
    <child link="rod"/>
    <origin xyz="0.05 0 0.02" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="rod">
    <inertial>
      <origin xyz="0.07 0.006 0" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="8e-5" ixy="0" ixz="2e-5" iyy="2.4e-3" iyz="0" izz="2.45e-3"/>
    </inertial>
    <visual>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.015 0.008"/></geometry>
      <material name="blue"><color rgba="0.2 0.4 0.8 1"/></material>
    </visual>
  </link>

  <joint name="slider_joint" type="prismatic">
    <parent link="world"/>
    <child link="piston"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="1.0" effort="10000" velocity="100"/>
  </joint>

  <link name="piston">
    <inertial>
      <origin xyz="0.008 -0.003 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="3e-4" ixy="0" ixz="0" iyy="3e-4" iyz="0" izz="4e-4"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03" length="0.05"/></geometry>
      <material name="orange"><color rgba="0.9 0.5 0.1 1"/></material>
    </visual>
  </link>
</robot>
