<?xml version="1.0"?>
<!-- tests/meshes.rs: one mesh of each type, found through package:// (the package test_meshes
     is ws/src/group/test_meshes). -->
<robot name="meshes">
  <link name="base">
    <visual><geometry><mesh filename="package://test_meshes/meshes/tetra.stl"/></geometry></visual>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <link name="arm">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <visual><geometry><mesh filename="package://test_meshes/meshes/tetra.obj" scale="2 2 2"/></geometry></visual>
  </link>
  <joint name="j2" type="revolute">
    <parent link="arm"/><child link="hand"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <link name="hand">
    <inertial><mass value="0.5"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial>
    <visual><geometry><mesh filename="package://test_meshes/meshes/tetra.dae"/></geometry></visual>
  </link>
</robot>
