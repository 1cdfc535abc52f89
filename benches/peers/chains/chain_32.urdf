<?xml version="1.0"?>
<!-- Written by benches/peers/chains.py: a serial chain of 32 revolute links (0.1 m, 1 kg each, axes alternating Y and Z). Do not edit: run the script. -->
<robot name="chain_32">
  <link name="link_0">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.003333333333" ixy="0" ixz="0" iyy="0.003333333333" iyz="0" izz="0.003333333333"/>
    </inertial>
  </link>
  <joint name="joint_1" type="revolute">
    <parent link="link_0"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_1">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_2">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_3">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_4">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_5">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_6">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_7" type="revolute">
    <parent link="link_6"/>
    <child link="link_7"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_7">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_8" type="revolute">
    <parent link="link_7"/>
    <child link="link_8"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_8">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_9" type="revolute">
    <parent link="link_8"/>
    <child link="link_9"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_9">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_10" type="revolute">
    <parent link="link_9"/>
    <child link="link_10"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_10">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_11" type="revolute">
    <parent link="link_10"/>
    <child link="link_11"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_11">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_12" type="revolute">
    <parent link="link_11"/>
    <child link="link_12"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_12">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_13" type="revolute">
    <parent link="link_12"/>
    <child link="link_13"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_13">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_14" type="revolute">
    <parent link="link_13"/>
    <child link="link_14"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_14">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_15" type="revolute">
    <parent link="link_14"/>
    <child link="link_15"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_15">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_16" type="revolute">
    <parent link="link_15"/>
    <child link="link_16"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_16">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_17" type="revolute">
    <parent link="link_16"/>
    <child link="link_17"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_17">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_18" type="revolute">
    <parent link="link_17"/>
    <child link="link_18"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_18">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_19" type="revolute">
    <parent link="link_18"/>
    <child link="link_19"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_19">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_20" type="revolute">
    <parent link="link_19"/>
    <child link="link_20"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_20">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_21" type="revolute">
    <parent link="link_20"/>
    <child link="link_21"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_21">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_22" type="revolute">
    <parent link="link_21"/>
    <child link="link_22"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_22">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_23" type="revolute">
    <parent link="link_22"/>
    <child link="link_23"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_23">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_24" type="revolute">
    <parent link="link_23"/>
    <child link="link_24"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_24">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_25" type="revolute">
    <parent link="link_24"/>
    <child link="link_25"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_25">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_26" type="revolute">
    <parent link="link_25"/>
    <child link="link_26"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_26">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_27" type="revolute">
    <parent link="link_26"/>
    <child link="link_27"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_27">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_28" type="revolute">
    <parent link="link_27"/>
    <child link="link_28"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_28">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_29" type="revolute">
    <parent link="link_28"/>
    <child link="link_29"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_29">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_30" type="revolute">
    <parent link="link_29"/>
    <child link="link_30"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_30">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_31" type="revolute">
    <parent link="link_30"/>
    <child link="link_31"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_31">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_32" type="revolute">
    <parent link="link_31"/>
    <child link="link_32"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_32">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
</robot>
