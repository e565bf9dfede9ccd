<?xml version="1.0"?>
<!--
  A three-joint desktop leg: a foot (sole plate) on the ground, a shank on the ankle joint, a
  thigh on the knee joint and a trunk on the hip joint, all revolute about +y. 1.35 kg and
  0.44 m in all. SI units; REP-103 axes (x forward, y left, z up).

  zmp-sim builds both the rapier bodies and the zmp-core `Chain<f64, 3>` (through
  `zmp_core::any`) from this file; the conventions are those of models/leg.urdf (sole box,
  corner_k links on the sole plane, point_<NAME> links, <dynamics> friction, <limit effort>).

  Each link is a uniform 30 x 40 mm (x by y) bar of length L with its COM at mid-length on
  the link's +z axis; about the COM, I_yy = m (L^2 + 0.03^2) / 12,
  I_xx = m (L^2 + 0.04^2) / 12, I_zz = m (0.03^2 + 0.04^2) / 12.

  Parameters:
    foot   0.25 kg, COM (0.03, 0, -0.03) from the ankle; sole 160 x 80 mm, heel x = -0.05,
           toe x = 0.11, right y = -0.04, left y = 0.04; ankle height h = 0.04; corner
           sensors at (-0.045, +-0.035) and (0.105, +-0.035) on the sole plane (as the leg).
    shank  0.30 kg, L = 0.14 m, COM (0, 0.07), I_yy = 5.125e-4 kg m^2 (knee at (0, 0.14)).
    thigh  0.35 kg, L = 0.14 m, COM (0, 0.07), I_yy = 5.9792e-4 kg m^2 (hip at (0, 0.14)).
    trunk  0.45 kg, L = 0.16 m, COM (0, 0.08), I_yy = 9.9375e-4 kg m^2.
    points A (0, 0.15), B (0, 0.08), C (0, 0.04) on the trunk (top, COM height, low).
    ankle  range +-0.8 rad, 2 N m, friction 0.004 N m Coulomb + 5e-4 N m s/rad viscous.
    knee   range +-1.5 rad, 2 N m, friction 0.002 N m Coulomb + 5e-4 N m s/rad viscous.
    hip    range +-1.5 rad, 2 N m, friction 0.002 N m Coulomb + 5e-4 N m s/rad viscous.
  Upright (all angles 0) the COM of the links above the foot is 0.233 m above the ankle.
-->
<robot name="leg3">
  <link name="foot">
    <inertial>
      <origin xyz="0.03 0 -0.03" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="1.417e-4" ixy="0" ixz="0" iyy="5.417e-4" iyz="0" izz="6.667e-4"/>
    </inertial>
    <visual name="sole">
      <origin xyz="0.03 0 -0.038" rpy="0 0 0"/>
      <geometry><box size="0.16 0.08 0.004"/></geometry>
    </visual>
  </link>

  <link name="corner_0"/>
  <link name="corner_1"/>
  <link name="corner_2"/>
  <link name="corner_3"/>
  <joint name="corner_0_joint" type="fixed">
    <parent link="foot"/><child link="corner_0"/>
    <origin xyz="-0.045 0.035 -0.04" rpy="0 0 0"/>
  </joint>
  <joint name="corner_1_joint" type="fixed">
    <parent link="foot"/><child link="corner_1"/>
    <origin xyz="-0.045 -0.035 -0.04" rpy="0 0 0"/>
  </joint>
  <joint name="corner_2_joint" type="fixed">
    <parent link="foot"/><child link="corner_2"/>
    <origin xyz="0.105 0.035 -0.04" rpy="0 0 0"/>
  </joint>
  <joint name="corner_3_joint" type="fixed">
    <parent link="foot"/><child link="corner_3"/>
    <origin xyz="0.105 -0.035 -0.04" rpy="0 0 0"/>
  </joint>

  <link name="shank">
    <inertial>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <mass value="0.30"/>
      <inertia ixx="5.3e-4" ixy="0" ixz="0" iyy="5.125e-4" iyz="0" izz="6.25e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><box size="0.03 0.04 0.14"/></geometry>
    </visual>
  </link>
  <joint name="ankle" type="revolute">
    <parent link="foot"/><child link="shank"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="2.0" velocity="10.0"/>
    <dynamics damping="0.0005" friction="0.004"/>
  </joint>

  <link name="thigh">
    <inertial>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="6.1833e-4" ixy="0" ixz="0" iyy="5.9792e-4" iyz="0" izz="7.2917e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><box size="0.03 0.04 0.14"/></geometry>
    </visual>
  </link>
  <joint name="knee" type="revolute">
    <parent link="shank"/><child link="thigh"/>
    <origin xyz="0 0 0.14" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="2.0" velocity="10.0"/>
    <dynamics damping="0.0005" friction="0.002"/>
  </joint>

  <link name="trunk">
    <inertial>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <mass value="0.45"/>
      <inertia ixx="1.02e-3" ixy="0" ixz="0" iyy="9.9375e-4" iyz="0" izz="9.375e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.03 0.04 0.16"/></geometry>
    </visual>
  </link>
  <joint name="hip" type="revolute">
    <parent link="thigh"/><child link="trunk"/>
    <origin xyz="0 0 0.14" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="2.0" velocity="10.0"/>
    <dynamics damping="0.0005" friction="0.002"/>
  </joint>

  <link name="point_A"/>
  <link name="point_B"/>
  <link name="point_C"/>
  <joint name="point_A_joint" type="fixed">
    <parent link="trunk"/><child link="point_A"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <joint name="point_B_joint" type="fixed">
    <parent link="trunk"/><child link="point_B"/>
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
  </joint>
  <joint name="point_C_joint" type="fixed">
    <parent link="trunk"/><child link="point_C"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
  </joint>
</robot>
