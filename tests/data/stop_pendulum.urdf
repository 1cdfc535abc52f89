<?xml version="1.0"?>
<!-- A pendulum with joint stops, for tests/stops.rs and tests/mcap_log.rs: a 1 kg bob, its
     centre of mass 0.5 m below the pivot, own inertia 0.01 kg m^2 on each axis (so about the
     pivot J = 0.26 kg m^2), swinging about +Y; gravity pulls q towards 0. The stops are at
     0.3 rad and 3.0 rad. -->
<robot name="stop_pendulum">
  <link name="world"/>
  <joint name="pivot" type="revolute">
    <parent link="world"/><child link="bob"/>
    <origin xyz="0 0 1"/><axis xyz="0 1 0"/>
    <limit lower="0.3" upper="3.0" effort="10" velocity="20"/>
  </joint>
  <link name="bob">
    <inertial><origin xyz="0 0 -0.5"/><mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
</robot>
