<?xml version="1.0"?>
<!-- Twelve moving links "l01" ... "l12" with impossible inertia tensors (moments (0, 0, 0.1)),
     each on a continuous joint about Y from the root: twelve warnings. 1 kg at 0.5 m each. -->
<robot name="many_warnings">
  <link name="base"/>
  <joint name="j01" type="continuous">
    <parent link="base"/>
    <child link="l01"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="l01">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="j02" type="continuous">
    <parent link="base"/>
    <child link="l02"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="l02">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="j03" type="continuous">
    <parent link="base"/>
    <child link="l03"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="l03">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="j04" type="continuous">
    <parent link="base"/>
    <child link="l04"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="l04">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="j05" type="continuous">
    <parent link="base"/>
    <child link="l05"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="l05">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="j06" type="continuous">
    <parent link="base"/>
    <child link="l06"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="l06">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="j07" type="continuous">
    <parent link="base"/>
    <child link="l07"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="l07">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="j08" type="continuous">
    <parent link="base"/>
    <child link="l08"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="l08">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="j09" type="continuous">
    <parent link="base"/>
    <child link="l09"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="l09">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="j10" type="continuous">
    <parent link="base"/>
    <child link="l10"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="l10">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="j11" type="continuous">
    <parent link="base"/>
    <child link="l11"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="l11">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="j12" type="continuous">
    <parent link="base"/>
    <child link="l12"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="l12">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.1"/>
    </inertial>
  </link>
</robot>
