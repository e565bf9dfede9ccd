<?xml version="1.0"?>
<!--
  The paper's experimental leg (Fig. 8) at desktop size: a foot (sole plate) on the ground,
  a shank on the ankle joint and an upper link on the knee joint, both revolute about +y.
  1.05 kg and 0.36 m in all. SI units; REP-103 axes (x forward, y left, z up).

  This file is the single source of the robot: zmp-sim builds both the rapier bodies and the
  zmp-core `Chain<f64, 2>` from it, and a test asserts that the chain equals
  `zmp_core::reference::DESKTOP_LEG` to 1e-12.

  Conventions the loader (crates/zmp-sim/src/model.rs) relies on:
  - Every link frame has its origin at the joint that carries it; the foot's frame is at the
    ankle axis. All joint origins have rpy = 0 and every revolute axis is +y (planar chain).
  - The foot carries a <visual name="sole"> box: its extent in x and y is the sole rectangle
    and its bottom face is the sole plane z = -h.
  - Fixed child links of the foot named `corner_0` .. `corner_3` mark the four corner force
    sensors; their origins lie on the sole plane (z = -h) and give the ankle height h. The
    index is the order of the force readings.
  - Fixed child links named `point_<NAME>` (no inertial) are named points for disturbances:
    `point_A`, `point_B`, `point_C` on the upper link (the taps of Fig. 12).
  - <dynamics damping friction>: viscous (N m s/rad) and Coulomb (N m) joint friction, the
    defaults of the simulator's friction model (a scenario may override them).
  - <limit effort>: the joint's torque limit (N m), the default motor limit.

  Parameters:
    foot   0.25 kg, COM (0.03, 0, -0.03) from the ankle; sole 160 x 80 mm, heel x = -0.05,
           toe x = 0.11, right y = -0.04, left y = 0.04; ankle height h = 0.04; corner
           sensors at (-0.045, +-0.035) and (0.105, +-0.035) on the sole plane.
    shank  0.35 kg, I_yy = 7.5e-4 kg m^2 about its COM, COM (0, 0.08) in its frame, 0.16 m
           long (knee at (0, 0.16)).
    upper  0.45 kg, I_yy = 1.2e-3 kg m^2, COM (0, 0.10) in its frame, 0.16 m long.
    points A (0, 0.15), B (0, 0.10), C (0, 0.05) on the upper link (top, COM height, low).
    ankle  range +-0.8 rad, 2 N m, friction 0.004 N m Coulomb + 5e-4 N m s/rad viscous.
    knee   range +-1.5 rad, 2 N m, friction 0.002 N m Coulomb + 5e-4 N m s/rad viscous.
-->
<robot name="desktop_leg">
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
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="7.5e-4" ixy="0" ixz="0" iyy="7.5e-4" iyz="0" izz="5.0e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.03 0.04 0.16"/></geometry>
    </visual>
  </link>
  <joint name="ankle" type="revolute">
    <parent link="foot"/><child link="shank"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="2.0" velocity="10.0"/>
    <dynamics damping="0.0005" friction="0.004"/>
  </joint>

  <link name="upper">
    <inertial>
      <origin xyz="0 0 0.10" rpy="0 0 0"/>
      <mass value="0.45"/>
      <inertia ixx="1.2e-3" ixy="0" ixz="0" iyy="1.2e-3" iyz="0" izz="8.0e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.03 0.04 0.16"/></geometry>
    </visual>
  </link>
  <joint name="knee" type="revolute">
    <parent link="shank"/><child link="upper"/>
    <origin xyz="0 0 0.16" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="2.0" velocity="10.0"/>
    <dynamics damping="0.0005" friction="0.002"/>
  </joint>

  <link name="point_A"/>
  <link name="point_B"/>
  <link name="point_C"/>
  <joint name="point_A_joint" type="fixed">
    <parent link="upper"/><child link="point_A"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <joint name="point_B_joint" type="fixed">
    <parent link="upper"/><child link="point_B"/>
    <origin xyz="0 0 0.10" rpy="0 0 0"/>
  </joint>
  <joint name="point_C_joint" type="fixed">
    <parent link="upper"/><child link="point_C"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
  </joint>
</robot>
