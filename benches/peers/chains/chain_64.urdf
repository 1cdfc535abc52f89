<?xml version="1.0"?>
<!-- Written by benches/peers/chains.py: a serial chain of 64 revolute links (0.1 m, 1 kg each, axes alternating Y and Z). Do not edit: run the script. -->
<robot name="chain_64">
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
  <joint name="joint_33" type="revolute">
    <parent link="link_32"/>
    <child link="link_33"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_33">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_34" type="revolute">
    <parent link="link_33"/>
    <child link="link_34"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_34">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_35" type="revolute">
    <parent link="link_34"/>
    <child link="link_35"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_35">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_36" type="revolute">
    <parent link="link_35"/>
    <child link="link_36"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_36">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_37" type="revolute">
    <parent link="link_36"/>
    <child link="link_37"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_37">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_38" type="revolute">
    <parent link="link_37"/>
    <child link="link_38"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_38">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_39" type="revolute">
    <parent link="link_38"/>
    <child link="link_39"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_39">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_40" type="revolute">
    <parent link="link_39"/>
    <child link="link_40"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_40">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_41" type="revolute">
    <parent link="link_40"/>
    <child link="link_41"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_41">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_42" type="revolute">
    <parent link="link_41"/>
    <child link="link_42"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_42">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_43" type="revolute">
    <parent link="link_42"/>
    <child link="link_43"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_43">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_44" type="revolute">
    <parent link="link_43"/>
    <child link="link_44"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_44">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_45" type="revolute">
    <parent link="link_44"/>
    <child link="link_45"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_45">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_46" type="revolute">
    <parent link="link_45"/>
    <child link="link_46"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_46">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_47" type="revolute">
    <parent link="link_46"/>
    <child link="link_47"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_47">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_48" type="revolute">
    <parent link="link_47"/>
    <child link="link_48"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_48">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_49" type="revolute">
    <parent link="link_48"/>
    <child link="link_49"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_49">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_50" type="revolute">
    <parent link="link_49"/>
    <child link="link_50"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_50">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_51" type="revolute">
    <parent link="link_50"/>
    <child link="link_51"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_51">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_52" type="revolute">
    <parent link="link_51"/>
    <child link="link_52"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_52">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_53" type="revolute">
    <parent link="link_52"/>
    <child link="link_53"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_53">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_54" type="revolute">
    <parent link="link_53"/>
    <child link="link_54"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_54">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_55" type="revolute">
    <parent link="link_54"/>
    <child link="link_55"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_55">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_56" type="revolute">
    <parent link="link_55"/>
    <child link="link_56"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_56">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_57" type="revolute">
    <parent link="link_56"/>
    <child link="link_57"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_57">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_58" type="revolute">
    <parent link="link_57"/>
    <child link="link_58"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_58">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_59" type="revolute">
    <parent link="link_58"/>
    <child link="link_59"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_59">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_60" type="revolute">
    <parent link="link_59"/>
    <child link="link_60"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_60">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_61" type="revolute">
    <parent link="link_60"/>
    <child link="link_61"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_61">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_62" type="revolute">
    <parent link="link_61"/>
    <child link="link_62"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_62">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_63" type="revolute">
    <parent link="link_62"/>
    <child link="link_63"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_63">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
  <joint name="joint_64" type="revolute">
    <parent link="link_63"/>
    <child link="link_64"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="link_64">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="6.666666667e-05" ixy="0" ixz="0" iyy="0.0008666666667" iyz="0" izz="0.0008666666667"/>
    </inertial>
  </link>
</robot>
