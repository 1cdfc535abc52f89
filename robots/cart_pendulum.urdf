<?xml version="1.0"?>
<!--
  A cart carrying a pendulum, for the kinetostat hybrid-dynamics tests (tests/hybrid.rs) and
  the scenario robots/cart_pendulum.toml: the cart's position is prescribed, the pendulum swings
  freely (passive), so the pendulum only moves because the cart accelerates under it.

  Physical picture: a 2 kg cart on a straight rail along the world X axis, 1 m above the ground,
  and a 1 kg point-like bob on a massless rod of 0.5 m hanging from a pivot on the cart.

  Frames:
  - world: the ground, Z up, gravity (0, 0, -9.81) m/s^2. Massless root.
  - joint "cart" (prismatic): origin at (0, 0, 1) in the world, rpy = 0, axis +X. x = 0 is the
    middle of the rail; the rail is +-1 m long (<limit>).
  - link "cart": 2 kg, CoM at its frame origin (on the pivot). Its inertia (a 0.3 x 0.2 x 0.1 m
    box) never matters: the cart only translates.
  - joint "pivot" (revolute): at the cart frame's origin, rpy = 0, axis (0, -1, 0). With this
    direction a positive angle theta swings the bob towards +X: the bob's position relative to
    the pivot is (l sin(theta), 0, -l cos(theta)), theta = 0 hanging straight down. The equation of
    motion is then the one written in ../shared/PHYSICS.md, with a minus sign on the cart's term:
      (m l^2 + I) theta'' = -m g l sin(theta) - m l x'' cos(theta),
    and the cart's motor force is
      F = (M + m) x'' + m l (theta'' cos(theta) - theta'^2 sin(theta)).
    (With the axis +Y, theta would change sign and the cart's term would carry a plus sign.)
    The limits +-3.1 rad are never reached in the tests (they stay below 0.5 rad).
    No <dynamics>: no damping, the pivot is frictionless.
  - link "bob": 1 kg, CoM at (0, 0, -0.5) in the pivot frame (l = 0.5 m). Its own inertia about
    its centre is 1e-6 kg m^2 on each axis (I = 1e-6: point-like, yet a valid rigid body).
-->
<robot name="cart_pendulum">
  <link name="world"/>

  <joint name="cart" type="prismatic">
    <parent link="world"/>
    <child link="cart"/>
    <origin xyz="0 0 1" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="100" velocity="5"/>
  </joint>

  <link name="cart">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.008333333333" ixy="0" ixz="0" iyy="0.016666666667" iyz="0" izz="0.021666666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3 0.2 0.1"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.55 1"/></material>
    </visual>
  </link>

  <joint name="pivot" type="revolute">
    <parent link="cart"/>
    <child link="bob"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.1" upper="3.1" effort="100" velocity="20"/>
  </joint>

  <link name="bob">
    <inertial>
      <origin xyz="0 0 -0.5" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <geometry><cylinder radius="0.005" length="0.5"/></geometry>
      <material name="dark"><color rgba="0.2 0.2 0.2 1"/></material>
    </visual>
    <visual>
      <origin xyz="0 0 -0.5" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="orange"><color rgba="0.9 0.5 0.1 1"/></material>
    </visual>
  </link>
</robot>
