<?xml version="1.0"?>
<!--
  A planar crank-rocker four-bar, for the closed-chain scenario robots/four_bar.toml and the tests
  of tests/it/closed_chains.rs.

  Dimensions (our choice, a textbook Grashof crank-rocker): ground O2O4 = d = 0.30 m, crank
  a = 0.10 m, coupler b = 0.28 m, rocker c = 0.25 m. Grashof: s + l = 0.10 + 0.30 = 0.40 <=
  p + q = 0.28 + 0.25 = 0.53, and the shortest link is the crank, next to the ground: the crank
  turns fully and the rocker rocks, between 1.625 and 2.499 rad (93.1 to 143.2 deg). The
  transmission angle stays between 43.9 and 97.8 deg, above the usual 40 deg design minimum.

  The loop is cut open at the coupler-rocker pin B: this file is the tree
      world -(crank_joint, continuous)-> crank -(coupler_joint, continuous)-> coupler
      world -(rocker_joint, revolute)-> rocker
  and the scenario's [[closures]] entry "coupler_rocker" (a revolute about Z) joins the coupler's
  far end, (0.28, 0, 0.01) in the coupler frame, to the rocker's tip, (0.25, 0, 0) in the rocker
  frame. Four revolutes about parallel axes in 3-D: three redundant constraints (the
  out-of-plane reactions are statically indeterminate).

  Frames and numbers (all our choices):
  - The mechanism moves in the world XY plane, Y up (gravity (0, -9.81, 0) in the scenario, in
    the plane of motion). Every axis is +Z. The crank pivot O2 is the world origin, the rocker
    pivot O4 is at x = 0.30 m.
  - Layers as in a real linkage: crank at z = 0, coupler at z = 0.01, rocker at z = 0.02.
  - crank_joint at O2: position theta2 = the crank angle from +X (driven).
  - crank: pin A at (0.1, 0, 0.01) in its frame. 0.5 kg, CoM (0.04, 0.008, 0); inertia about the
    CoM ixx 1e-4, iyy 5.5e-4, izz 6e-4 kg m^2.
  - coupler_joint at A: position theta3 - theta2 (theta3: the coupler's line A->B from +X).
  - coupler: B at (0.28, 0, 0.01) in its frame. 1.2 kg, CoM off the line A-B at (0.12, 0.04, 0)
    (a coupler plate); inertia about the CoM ixx 1.5e-3, iyy 1e-2, izz 1.1e-2 kg m^2.
  - rocker_joint at O4 = (0.3, 0, 0.02): position theta4 = the rocker's line O4->B from +X.
  - rocker: B at (0.25, 0, 0) in its frame. 0.9 kg, CoM (0.12, -0.01, 0); inertia about the CoM
    ixx 2e-4, iyy 4.9e-3, izz 5e-3 kg m^2.
-->
<robot name="four_bar">
  <link name="world"/>

  <joint name="crank_joint" type="continuous">
    <parent link="world"/>
    <child link="crank"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="crank">
    <inertial>
      <origin xyz="0.04 0.008 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="5.5e-4" iyz="0" izz="6e-4"/>
    </inertial>
    <visual>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.02 0.008"/></geometry>
      <material name="red"><color rgba="0.8 0.2 0.2 1"/></material>
    </visual>
  </link>

  <joint name="coupler_joint" type="continuous">
    <parent link="crank"/>
    <child link="coupler"/>
    <origin xyz="0.1 0 0.01" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="coupler">
    <inertial>
      <origin xyz="0.12 0.04 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="1.5e-3" ixy="0" ixz="0" iyy="1e-2" iyz="0" izz="1.1e-2"/>
    </inertial>
    <visual>
      <origin xyz="0.14 0 0" rpy="0 0 0"/>
      <geometry><box size="0.28 0.02 0.008"/></geometry>
      <material name="blue"><color rgba="0.2 0.4 0.8 1"/></material>
    </visual>
  </link>

  <joint name="rocker_joint" type="revolute">
    <parent link="world"/>
    <child link="rocker"/>
    <origin xyz="0.3 0 0.02" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.2" upper="3.2" effort="1000" velocity="100"/>
  </joint>

  <link name="rocker">
    <inertial>
      <origin xyz="0.12 -0.01 0" rpy="0 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="2e-4" ixy="0" ixz="0" iyy="4.9e-3" iyz="0" izz="5e-3"/>
    </inertial>
    <visual>
      <origin xyz="0.125 0 0" rpy="0 0 0"/>
      <geometry><box size="0.25 0.02 0.008"/></geometry>
      <material name="green"><color rgba="0.2 0.7 0.3 1"/></material>
    </visual>
  </link>
</robot>
