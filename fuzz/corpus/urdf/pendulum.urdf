<?xml version="1.0"?>
<!--
  The Section 3 rig (Fig. 3): a weight on a rod (a simple inverted pendulum standing in for
  the robot body) on an ankle joint over a foot plate with four corner force sensors
  (FlexiForce A101-25 in the paper). As in the paper the ankle height is 0: the ankle axis
  lies on the sole plane, so the ankle torque is tau = -F_N delta_ZMP + m_0 g x_0 (eq. 7 with
  the plate's weight). SI units; REP-103 axes (x forward, y left, z up).

  zmp-sim builds both the rapier bodies and the zmp-core `Chain<f64, 1>` from this file; the
  conventions are those of models/leg.urdf (sole box, corner_k links, point_<NAME> links,
  <dynamics> friction, <limit effort>).

  Parameters:
    plate     0.30 kg, COM (0.03, 0, 0.003) from the ankle (a 6 mm plate above the sole
              plane); sole 160 x 80 mm: heel x = -0.05, toe x = 0.11, y = +-0.04; h = 0;
              corner sensors at (-0.045, +-0.035) and (0.105, +-0.035).
    pendulum  0.60 kg (a 0.5 kg weight at 0.30 m on a 0.1 kg rod), COM (0, 0.275),
              I_yy = 2.7e-3 kg m^2 about the COM; named points `point_weight` (0, 0.30) and
              `point_mid` (0, 0.15).
    ankle     range +-0.6 rad, 3 N m, friction 0.004 N m Coulomb + 5e-4 N m s/rad viscous.
-->
<robot name="pendulum_rig">
  <link name="foot">
    <inertial>
      <origin xyz="0.03 0 0.003" rpy="0 0 0"/>
      <mass value="0.30"/>
      <inertia ixx="1.61e-4" ixy="0" ixz="0" iyy="6.41e-4" iyz="0" izz="8.0e-4"/>
    </inertial>
    <visual name="sole">
      <origin xyz="0.03 0 0.003" rpy="0 0 0"/>
      <geometry><box size="0.16 0.08 0.006"/></geometry>
    </visual>
  </link>

  <link name="corner_0"/>
  <link name="corner_1"/>
  <link name="corner_2"/>
  <link name="corner_3"/>
  <joint name="corner_0_joint" type="fixed">
    <parent link="foot"/><child link="corner_0"/>
    <origin xyz="-0.045 0.035 0" rpy="0 0 0"/>
  </joint>
  <joint name="corner_1_joint" type="fixed">
    <parent link="foot"/><child link="corner_1"/>
    <origin xyz="-0.045 -0.035 0" rpy="0 0 0"/>
  </joint>
  <joint name="corner_2_joint" type="fixed">
    <parent link="foot"/><child link="corner_2"/>
    <origin xyz="0.105 0.035 0" rpy="0 0 0"/>
  </joint>
  <joint name="corner_3_joint" type="fixed">
    <parent link="foot"/><child link="corner_3"/>
    <origin xyz="0.105 -0.035 0" rpy="0 0 0"/>
  </joint>

  <link name="pendulum">
    <inertial>
      <origin xyz="0 0 0.275" rpy="0 0 0"/>
      <mass value="0.60"/>
      <inertia ixx="2.7e-3" ixy="0" ixz="0" iyy="2.7e-3" iyz="0" izz="1.0e-4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.004" length="0.30"/></geometry>
    </visual>
    <visual>
      <origin xyz="0 0 0.30" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </visual>
  </link>
  <joint name="ankle" type="revolute">
    <parent link="foot"/><child link="pendulum"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="0.6" effort="3.0" velocity="10.0"/>
    <dynamics damping="0.0005" friction="0.004"/>
  </joint>

  <link name="point_weight"/>
  <link name="point_mid"/>
  <joint name="point_weight_joint" type="fixed">
    <parent link="pendulum"/><child link="point_weight"/>
    <origin xyz="0 0 0.30" rpy="0 0 0"/>
  </joint>
  <joint name="point_mid_joint" type="fixed">
    <parent link="pendulum"/><child link="point_mid"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
</robot>
