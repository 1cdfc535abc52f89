<!-- BAD INPUT: the <limit> of joint "j1" has no velocity attribute (URDF before 1.2 needs one). -->
<robot name="bad">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10"/>
  </joint>
  <link name="l1">
    <inertial>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    
  </link>
</robot>
