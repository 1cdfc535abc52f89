<?xml version="1.0"?>
<!-- Elements that are not URDF: a xacro include (the xacro namespace is declared), four
     <gazebo> (one with children of its own, which are skipped with it), a <transmission> and an
     unknown tag inside the link "arm". The arm on the revolute joint "shoulder" (axis Y) is
     horizontal: 2 kg at 0.5 m.
     tests/urdf_tolerance.rs counts the lines of this file: edit with care. -->
<robot name="skipped" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="common.xacro"/>
  <link name="base"/>
  <gazebo reference="base">
    <material>Gazebo/Grey</material>
    <plugin name="p" filename="libp.so"><robotNamespace>/r</robotNamespace></plugin>
  </gazebo>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="100" velocity="1"/>
  </joint>
  <gazebo reference="arm"/>
  <link name="arm">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/>
    </inertial>
    <sensor_mount frame="tip"/>
  </link>
  <transmission name="t1">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="shoulder"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="m1"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <gazebo/>
  <gazebo>
    <static>false</static>
  </gazebo>
</robot>
