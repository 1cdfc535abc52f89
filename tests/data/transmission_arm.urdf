<?xml version="1.0"?>
<!-- A two-joint arm with its drives described as ROS does, for tests/transmissions.rs:
     - "shoulder", revolute about Y, <dynamics damping="0.1" friction="0.3"/> (N·m·s/rad, N·m),
       driven through a transmission_interface SimpleTransmission of reduction 100 (ROS 1);
     - "slider", prismatic along X, no <dynamics>, driven by a ball screw of lead 5 mm through a
       pr2-style SimpleTransmission: 2π/0.005 = 1256.6370614359173 motor radians per metre.
     The base is a cylinder of 4 kg (radius 0.1 m, height 0.1 m), the upper arm a
     0.4 m × 0.05 m × 0.05 m aluminium bar of 1.2 kg, the carriage a 0.08 m × 0.06 m × 0.04 m
     block of 0.5 kg, each tensor that of its solid about its centre. -->
<robot name="transmission_arm">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.0133" ixy="0" ixz="0" iyy="0.0133" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.57" upper="1.57" effort="40" velocity="2.0"/>
    <dynamics damping="0.1" friction="0.3"/>
  </joint>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.01625" iyz="0" izz="0.01625"/>
    </inertial>
  </link>
  <joint name="slider" type="prismatic">
    <parent link="upper_arm"/>
    <child link="carriage"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.25" effort="200" velocity="0.5"/>
  </joint>
  <link name="carriage">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="2.1667e-4" ixy="0" ixz="0" iyy="3.3333e-4" iyz="0" izz="4.1667e-4"/>
    </inertial>
  </link>
  <transmission name="shoulder_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="shoulder">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="shoulder_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>100</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="slider_trans" type="pr2_mechanism_model/SimpleTransmission">
    <joint name="slider"/>
    <actuator name="slider_motor"/>
    <mechanicalReduction>1256.6370614359173</mechanicalReduction>
  </transmission>
</robot>
