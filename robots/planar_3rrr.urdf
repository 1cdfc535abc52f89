<?xml version="1.0"?>
<!--
  A planar 3-RRR parallel manipulator, for the closed-chain scenario robots/planar_3rrr.toml and
  the tests of tests/it/parallel_3rrr.rs.

  Three legs, each an actuated revolute at a base point B_i, a proximal link (B_i -> elbow E_i,
  L1 = 0.25 m), a passive revolute at E_i, a distal link (E_i -> P_i, L2 = 0.25 m) and a passive
  revolute at the platform's attachment point P_i. The base points lie on a circle of radius
  0.4 m about the world origin, at 90, 210 and 330 deg; the attachment points on a circle of
  radius 0.1 m about the platform's centre C, at the same angles in the platform's frame.

  The loops are cut open at P_2 and P_3: this file is the tree
      world -(base_joint_1)-> proximal_1 -(elbow_joint_1)-> distal_1 -(wrist_joint_1)-> platform
      platform -(payload_mount, fixed)-> payload
      world -(base_joint_2)-> proximal_2 -(elbow_joint_2)-> distal_2
      world -(base_joint_3)-> proximal_3 -(elbow_joint_3)-> distal_3
  and the scenario's two [[closures]] (revolutes about Z), "wrist_2" and "wrist_3", join the
  distal tips of legs 2 and 3, (0.25, 0, 0.01) in their distal frames, to P_2 and P_3 on the
  platform. Two planar loops of revolutes about parallel axes in 3-D: each closure's five
  constraints have rank 2 (the in-plane force), so 6 of the 10 are redundant and the out-of-plane
  reactions of every loop joint are statically indeterminate.

  Dimensions and why (our choices): with the platform centred and level (the home pose) each leg
  spans |B_i P_i| = 0.4 - 0.1 = 0.3 m with two 0.25 m links, the elbow 0.2 m off the line B_i P_i
  on its left (seen from B_i): the elbow angle between proximal and distal is 106 deg, far from
  the legs' own singularities (stretched or folded, 0 or 180 deg), and the three distal lines pass
  0.08 m from C in a 3-fold pattern, far from the parallel (type II) singularity where they would
  meet in one point. Over the scenario's motion |sin(elbow angle)| stays above 0.89 and the
  platform's Jacobian (its rows: each distal line's direction and its moment arm about C over
  0.1 m) keeps a condition number below 1.51 (1.13 at home); tests/it/parallel_3rrr.rs asserts
  both.

  Frames and numbers (all our choices):
  - The manipulator moves in the world XY plane, Y up (gravity (0, -9.81, 0) in the scenario, in
    the plane of motion). Every axis is +Z.
  - Layers: proximal links at z = 0, distal links at z = 0.01, the platform at z = 0.02, the
    payload's frame at z = 0.03.
  - base_joint_i at B_1 = (0, 0.4, 0), B_2 = (-0.346410161513775, -0.2, 0),
    B_3 = (0.346410161513775, -0.2, 0), rpy 0: position theta_i = the proximal's line B_i -> E_i
    from +X (driven).
  - proximal_i: E_i at (0.25, 0, 0.01) in its frame. 0.6 kg, CoM (0.11, 0.006, 0); inertia about
    the CoM ixx 1e-4, iyy 3.45e-3, izz 3.5e-3 kg m^2.
  - elbow_joint_i at E_i: position psi_i - theta_i (psi_i: the distal's line E_i -> P_i from +X).
  - distal_i: P_i at (0.25, 0, 0.01) in its frame. 0.4 kg, CoM (0.13, -0.005, 0); inertia about
    the CoM ixx 6e-5, iyy 2.15e-3, izz 2.2e-3 kg m^2.
  - wrist_joint_1 at P_1: position phi - psi_1 (phi: the platform's angle).
  - platform: its frame's origin at P_1, its X axis along +X at phi = 0. In its frame P_1 = (0, 0),
    P_2 = (-0.0866025403784439, -0.15), P_3 = (0.0866025403784439, -0.15), the centre
    C = (0, -0.1). A plate of 0.5 kg, CoM (0.004, -0.097, 0) (near C); inertia about the CoM
    ixx 1.25e-3, iyy 1.3e-3, izz 2.5e-3 kg m^2.
  - payload_mount (fixed): at C, 0.01 above the plate, (0, -0.1, 0.01), rpy (0, 0, 0.5).
  - payload: 1.5 kg, CoM (0.01, 0.005, 0.03) in its frame; inertia about the CoM ixx 1e-3,
    iyy 1.1e-3, izz 1.2e-3 kg m^2.
-->
<robot name="planar_3rrr">
  <link name="world"/>

  <!-- Leg 1: it carries the platform. -->
  <joint name="base_joint_1" type="continuous">
    <parent link="world"/>
    <child link="proximal_1"/>
    <origin xyz="0 0.4 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="proximal_1">
    <inertial>
      <origin xyz="0.11 0.006 0" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="3.45e-3" iyz="0" izz="3.5e-3"/>
    </inertial>
    <visual>
      <origin xyz="0.125 0 0" rpy="0 0 0"/>
      <geometry><box size="0.25 0.02 0.008"/></geometry>
      <material name="red"><color rgba="0.8 0.2 0.2 1"/></material>
    </visual>
  </link>

  <joint name="elbow_joint_1" type="continuous">
    <parent link="proximal_1"/>
    <child link="distal_1"/>
    <origin xyz="0.25 0 0.01" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="distal_1">
    <inertial>
      <origin xyz="0.13 -0.005 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="6e-5" ixy="0" ixz="0" iyy="2.15e-3" iyz="0" izz="2.2e-3"/>
    </inertial>
    <visual>
      <origin xyz="0.125 0 0" rpy="0 0 0"/>
      <geometry><box size="0.25 0.016 0.008"/></geometry>
      <material name="blue"><color rgba="0.2 0.4 0.8 1"/></material>
    </visual>
  </link>

  <joint name="wrist_joint_1" type="continuous">
    <parent link="distal_1"/>
    <child link="platform"/>
    <origin xyz="0.25 0 0.01" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="platform">
    <inertial>
      <origin xyz="0.004 -0.097 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="1.25e-3" ixy="0" ixz="0" iyy="1.3e-3" iyz="0" izz="2.5e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.1 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.006"/></geometry>
      <material name="grey"><color rgba="0.6 0.6 0.6 1"/></material>
    </visual>
  </link>

  <joint name="payload_mount" type="fixed">
    <parent link="platform"/>
    <child link="payload"/>
    <origin xyz="0 -0.1 0.01" rpy="0 0 0.5"/>
  </joint>

  <link name="payload">
    <inertial>
      <origin xyz="0.01 0.005 0.03" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1.1e-3" iyz="0" izz="1.2e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.06"/></geometry>
      <material name="orange"><color rgba="0.9 0.6 0.1 1"/></material>
    </visual>
  </link>

  <!-- Leg 2: ends at its distal link; the closure wrist_2 joins its tip to P_2. -->
  <joint name="base_joint_2" type="continuous">
    <parent link="world"/>
    <child link="proximal_2"/>
    <origin xyz="-0.346410161513775 -0.2 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="proximal_2">
    <inertial>
      <origin xyz="0.11 0.006 0" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="3.45e-3" iyz="0" izz="3.5e-3"/>
    </inertial>
    <visual>
      <origin xyz="0.125 0 0" rpy="0 0 0"/>
      <geometry><box size="0.25 0.02 0.008"/></geometry>
      <material name="red"><color rgba="0.8 0.2 0.2 1"/></material>
    </visual>
  </link>

  <joint name="elbow_joint_2" type="continuous">
    <parent link="proximal_2"/>
    <child link="distal_2"/>
    <origin xyz="0.25 0 0.01" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="distal_2">
    <inertial>
      <origin xyz="0.13 -0.005 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="6e-5" ixy="0" ixz="0" iyy="2.15e-3" iyz="0" izz="2.2e-3"/>
    </inertial>
    <visual>
      <origin xyz="0.125 0 0" rpy="0 0 0"/>
      <geometry><box size="0.25 0.016 0.008"/></geometry>
      <material name="blue"><color rgba="0.2 0.4 0.8 1"/></material>
    </visual>
  </link>

  <!-- Leg 3: ends at its distal link; the closure wrist_3 joins its tip to P_3. -->
  <joint name="base_joint_3" type="continuous">
    <parent link="world"/>
    <child link="proximal_3"/>
    <origin xyz="0.346410161513775 -0.2 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="proximal_3">
    <inertial>
      <origin xyz="0.11 0.006 0" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="3.45e-3" iyz="0" izz="3.5e-3"/>
    </inertial>
    <visual>
      <origin xyz="0.125 0 0" rpy="0 0 0"/>
      <geometry><box size="0.25 0.02 0.008"/></geometry>
      <material name="red"><color rgba="0.8 0.2 0.2 1"/></material>
    </visual>
  </link>

  <joint name="elbow_joint_3" type="continuous">
    <parent link="proximal_3"/>
    <child link="distal_3"/>
    <origin xyz="0.25 0 0.01" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="distal_3">
    <inertial>
      <origin xyz="0.13 -0.005 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="6e-5" ixy="0" ixz="0" iyy="2.15e-3" iyz="0" izz="2.2e-3"/>
    </inertial>
    <visual>
      <origin xyz="0.125 0 0" rpy="0 0 0"/>
      <geometry><box size="0.25 0.016 0.008"/></geometry>
      <material name="blue"><color rgba="0.2 0.4 0.8 1"/></material>
    </visual>
  </link>
</robot>
