<?xml version="1.0"?>
<!-- The two-finger gripper of mimic_gripper.urdf on a revolute wrist (a joint that a scenario
     holds still or prescribes, so rapier inserts it as kinematic). -->
<robot name="mimic_gripper_wrist">
  <link name="world"/>
  <joint name="mount" type="revolute">
    <parent link="world"/><child link="palm"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="50" velocity="5"/>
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
</robot>
