<?xml version="1.0"?>
<!-- A three-finger gripper: the right finger mimics the left one (multiplier -1, offset 0.002 m),
     the third finger (0.2 kg) mimics it with multiplier 2: two couplings share one leader. -->
<robot name="mimic_three_fingers">
  <link name="world"/>
  <joint name="mount" type="fixed">
    <parent link="world"/><child link="palm"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
  </joint>
  <link name="palm">
    <inertial><mass value="0.5"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
  </link>
  <joint name="left_finger_joint" type="prismatic">
    <parent link="palm"/><child link="left_finger"/>
    <origin xyz="0 0.02 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.05" upper="0.05" effort="20" velocity="0.5"/>
  </joint>
  <link name="left_finger">
    <inertial><origin xyz="0 0 -0.03"/><mass value="0.1"/><inertia ixx="3e-5" ixy="0" ixz="0" iyy="3e-5" iyz="0" izz="1e-6"/></inertial>
  </link>
  <joint name="right_finger_joint" type="prismatic">
    <parent link="palm"/><child link="right_finger"/>
    <origin xyz="0 -0.02 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.05" upper="0.05" effort="20" velocity="0.5"/>
    <mimic joint="left_finger_joint" multiplier="-1" offset="0.002"/>
  </joint>
  <link name="right_finger">
    <inertial><origin xyz="0 0 -0.03"/><mass value="0.1"/><inertia ixx="3e-5" ixy="0" ixz="0" iyy="3e-5" iyz="0" izz="1e-6"/></inertial>
  </link>
  <joint name="third_finger_joint" type="prismatic">
    <parent link="palm"/><child link="third_finger"/>
    <origin xyz="0.02 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="0.1" effort="20" velocity="1.0"/>
    <mimic joint="left_finger_joint" multiplier="2" offset="0"/>
  </joint>
  <link name="third_finger">
    <inertial><origin xyz="0 0 -0.03"/><mass value="0.2"/><inertia ixx="6e-5" ixy="0" ixz="0" iyy="6e-5" iyz="0" izz="2e-6"/></inertial>
  </link>
</robot>
