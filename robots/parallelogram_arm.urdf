<?xml version="1.0"?>
<!--
  A two-joint arm with a palletizer's parallelogram, for the closed-chain scenario
  robots/parallelogram_arm.toml and the tests of tests/it/closed_chains.rs.

  Physical picture: the shoulder motor turns the upper arm; a second motor on the same axis, the
  elbow drive, turns a short drive lever; a rod parallel to the upper arm joins the lever's end to
  the forearm's rear lever, behind the elbow. The four pins S (shoulder axis), E (elbow), P (the
  forearm's rear lever) and Q (the drive lever's end) are a parallelogram: SE = QP = 0.8 m and
  SQ = EP = 0.25 m. So the forearm, and the tool fixed at its far end, keep the drive lever's
  orientation whatever the shoulder does: with the elbow drive held, the tool stays level while
  the arm swings, as on a palletizer.

  The loop is cut open at P: this file is the tree
      world -(shoulder)-> upper_arm -(elbow)-> forearm -(tool_joint, fixed)-> tool
      world -(elbow_drive)-> drive_lever -(rod_joint)-> rod
  and the scenario's [[closures]] entry "rod_pin" (a revolute about Z) joins the rod's far end,
  (0.8, 0, 0) in the rod frame, to the forearm's rear lever, (-0.25, 0, 0.15) in the forearm frame.
  The planar loop of five revolutes about parallel axes is three times over-constrained in 3-D.

  Frames and numbers (all our choices):
  - The arm moves in the world XY plane, Y up: gravity (0, -9.81, 0) in the scenario, in the plane.
    Every axis is +Z. The shoulder axis S is at (0, 0.6, 0) (the base's height).
  - Layers: the upper arm and the forearm at z = 0, the drive lever and the rod at z = 0.15 (beside
    the arm, as the parallelogram's rod of a real palletizer).
  - shoulder: at S. Position theta1 = the upper arm's line S->E from +X.
  - upper_arm: E at (0.8, 0, 0). 12 kg, CoM (0.35, 0.02, 0); inertia about the CoM ixx 0.03,
    iyy 0.73, izz 0.75 kg m^2.
  - elbow: at E. Position = the forearm's angle psi (of its line E->tool from +X) less theta1.
  - forearm: the tool flange W at (1.0, 0, 0), the rear lever's pin P at (-0.25, 0, 0.15). 8 kg,
    CoM (0.35, 0.015, 0.01); inertia about the CoM ixx 0.02, iyy 0.79, izz 0.8 kg m^2.
  - tool_joint (fixed): at W, rpy 0. The tool's frame is the forearm's: level when psi = 0.
  - tool: a gripper with its case, 6 kg, CoM (0.02, -0.15, 0) below the flange; inertia about the
    CoM ixx 0.05, iyy 0.04, izz 0.06 kg m^2.
  - elbow_drive: at (0, 0.6, 0.15), on the shoulder's axis. Position = the drive lever's angle,
    which is the forearm's angle psi: the lever's pin Q is at (-0.25, 0, 0) in its frame, as P is
    in the forearm's.
  - drive_lever: 3 kg, CoM (-0.1, 0.01, 0); inertia about the CoM ixx 0.002, iyy 0.029,
    izz 0.03 kg m^2.
  - rod_joint: at Q. Position = the rod's angle (of its line Q->P, parallel to S->E: theta1)
    less psi.
  - rod: 0.8 m pin to pin along its frame's +X, 2 kg, CoM at mid-length (0.4, 0, 0); inertia about
    the CoM ixx 0.001, iyy 0.1067, izz 0.1067 kg m^2 (a slender bar, m l^2 / 12).
-->
<robot name="parallelogram_arm">
  <link name="world"/>

  <joint name="shoulder" type="revolute">
    <parent link="world"/>
    <child link="upper_arm"/>
    <origin xyz="0 0.6 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="3.0" effort="2000" velocity="5"/>
  </joint>

  <link name="upper_arm">
    <inertial>
      <origin xyz="0.35 0.02 0" rpy="0 0 0"/>
      <mass value="12"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.73" iyz="0" izz="0.75"/>
    </inertial>
    <visual>
      <origin xyz="0.4 0 0" rpy="0 0 0"/>
      <geometry><box size="0.8 0.08 0.06"/></geometry>
      <material name="yellow"><color rgba="0.95 0.75 0.1 1"/></material>
    </visual>
  </link>

  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.8 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.2" upper="3.2" effort="2000" velocity="5"/>
  </joint>

  <link name="forearm">
    <inertial>
      <origin xyz="0.35 0.015 0.01" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.79" iyz="0" izz="0.8"/>
    </inertial>
    <visual>
      <origin xyz="0.375 0 0" rpy="0 0 0"/>
      <geometry><box size="1.25 0.06 0.05"/></geometry>
      <material name="yellow"><color rgba="0.95 0.75 0.1 1"/></material>
    </visual>
  </link>

  <joint name="tool_joint" type="fixed">
    <parent link="forearm"/>
    <child link="tool"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/>
  </joint>

  <link name="tool">
    <inertial>
      <origin xyz="0.02 -0.15 0" rpy="0 0 0"/>
      <mass value="6"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.06"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.15 0" rpy="0 0 0"/>
      <geometry><box size="0.3 0.3 0.2"/></geometry>
      <material name="dark"><color rgba="0.25 0.25 0.25 1"/></material>
    </visual>
  </link>

  <joint name="elbow_drive" type="revolute">
    <parent link="world"/>
    <child link="drive_lever"/>
    <origin xyz="0 0.6 0.15" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="2000" velocity="5"/>
  </joint>

  <link name="drive_lever">
    <inertial>
      <origin xyz="-0.1 0.01 0" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.029" iyz="0" izz="0.03"/>
    </inertial>
    <visual>
      <origin xyz="-0.125 0 0" rpy="0 0 0"/>
      <geometry><box size="0.25 0.05 0.03"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.55 1"/></material>
    </visual>
  </link>

  <joint name="rod_joint" type="revolute">
    <parent link="drive_lever"/>
    <child link="rod"/>
    <origin xyz="-0.25 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.2" upper="3.2" effort="2000" velocity="5"/>
  </joint>

  <link name="rod">
    <inertial>
      <origin xyz="0.4 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.1067" iyz="0" izz="0.1067"/>
    </inertial>
    <visual>
      <origin xyz="0.4 0 0" rpy="0 0 0"/>
      <geometry><box size="0.8 0.025 0.025"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.55 1"/></material>
    </visual>
  </link>
</robot>
