<?xml version="1.0"?>
<!--
  A planar desktop biped: a trunk/pelvis body and two legs of the desktop leg's proportions
  (models/leg.urdf: 0.16 m segments, the ankle 0.04 m above the sole), each leg a hip, a knee
  and an ankle, all revolute about +y. 1.9 kg in all, the hip axis 0.36 m above the ground
  with the legs straight. SI units; REP-103 axes (x forward, y left, z up).

  zmp-core holds this robot as `zmp_core::biped::DESKTOP_BIPED`; in single support it is the
  serial chain from the stance foot (stance ankle, knee, hip, then swing hip, knee, ankle:
  `Biped::stance_chain`, docs/CONVENTIONS.md "The biped").

  The root is the pelvis (in the simulator it moves in the sagittal plane only: x, z, pitch).
  Joint order (the encoder vector of zmp_core::biped): left_hip, left_knee, left_ankle,
  right_hip, right_knee, right_ankle. Each joint angle is child relative to parent about +y.

  Conventions are those of models/leg.urdf, per foot:
  - Every link frame has its origin at the joint that carries it; the pelvis frame is at the
    hip axes. All joint origins have rpy = 0 and every revolute axis is +y.
  - The legs hang from the pelvis: the thigh's frame is at the hip, the knee 0.16 m below it;
    the shank's frame is at the knee, the ankle 0.16 m below; the foot's frame is at the
    ankle. At all angles 0 the robot stands straight with both feet flat.
  - The hips are at y = +-0.06 (left +y): the legs' lateral placement. It is the only y
    offset of the model and does not enter the planar chains.
  - Each foot carries a <visual name="sole"> box (its x-y extent is the sole rectangle, its
    bottom face the sole plane z = -h) and four massless fixed children
    `<side>_corner_0` .. `<side>_corner_3`, the corner force cells, in the layout and order
    of models/leg.urdf relative to the ankle.
  - Fixed links `point_<NAME>` are named points for disturbances: `point_A`, `point_B`,
    `point_C` on the trunk (top, COM height, low).
  - <dynamics damping friction>: viscous (N m s/rad) and Coulomb (N m) joint friction, as
    on the leg; <limit effort>: the joint's torque limit (N m), the default motor limit.

  Each segment is a uniform box (sizes in x, y, z); about its COM
  I_yy = m (x^2 + z^2) / 12, I_xx = m (y^2 + z^2) / 12, I_zz = m (x^2 + y^2) / 12.

  Parameters:
    pelvis 0.40 kg, box 0.06 x 0.14 x 0.12, COM (0, 0, 0.06) above the hip axes,
           I_yy = 6.0e-4 kg m^2.
    thigh  0.30 kg, box 0.03 x 0.04 x 0.16, COM (0, 0, -0.08), knee at (0, 0, -0.16),
           I_yy = 6.625e-4 kg m^2.
    shank  0.25 kg, box 0.03 x 0.04 x 0.16, COM (0, 0, -0.08), ankle at (0, 0, -0.16),
           I_yy = 5.5208e-4 kg m^2.
    foot   0.20 kg, box 0.16 x 0.08 x 0.02, COM (0.03, 0, -0.03) from the ankle,
           I_yy = 4.3333e-4 kg m^2; sole 160 x 80 mm, heel x = -0.05, toe x = 0.11,
           right y = -0.04, left y = 0.04 about the ankle; h = 0.04; corner cells at
           (-0.045, +-0.035) and (0.105, +-0.035) on the sole plane (as the leg).
    points A (0, 0, 0.12), B (0, 0, 0.06), C (0, 0, 0.02) on the pelvis.
    hips   range +-1.5 rad, 2 N m, friction 0.002 N m Coulomb + 5e-4 N m s/rad viscous.
    knees  range +-1.5 rad, 2 N m, friction 0.002 N m Coulomb + 5e-4 N m s/rad viscous.
    ankles range +-0.8 rad, 2 N m, friction 0.004 N m Coulomb + 5e-4 N m s/rad viscous.
  Standing straight, the COM is 0.2105 m above the ground (0.1705 m above the ankles).
-->
<robot name="desktop_biped">
  <link name="pelvis">
    <inertial>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <mass value="0.40"/>
      <inertia ixx="1.13333e-3" ixy="0" ixz="0" iyy="6.0e-4" iyz="0" izz="7.73333e-4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><box size="0.06 0.14 0.12"/></geometry>
    </visual>
  </link>

  <link name="point_A"/>
  <link name="point_B"/>
  <link name="point_C"/>
  <joint name="point_A_joint" type="fixed">
    <parent link="pelvis"/><child link="point_A"/>
    <origin xyz="0 0 0.12" rpy="0 0 0"/>
  </joint>
  <joint name="point_B_joint" type="fixed">
    <parent link="pelvis"/><child link="point_B"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
  </joint>
  <joint name="point_C_joint" type="fixed">
    <parent link="pelvis"/><child link="point_C"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
  </joint>

  <!-- Left leg (+y). -->
  <link name="left_thigh">
    <inertial>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <mass value="0.30"/>
      <inertia ixx="6.8e-4" ixy="0" ixz="0" iyy="6.625e-4" iyz="0" izz="6.25e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><box size="0.03 0.04 0.16"/></geometry>
    </visual>
  </link>
  <joint name="left_hip" type="revolute">
    <parent link="pelvis"/><child link="left_thigh"/>
    <origin xyz="0 0.06 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="2.0" velocity="10.0"/>
    <dynamics damping="0.0005" friction="0.002"/>
  </joint>

  <link name="left_shank">
    <inertial>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="5.66667e-4" ixy="0" ixz="0" iyy="5.52083e-4" iyz="0" izz="5.20833e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><box size="0.03 0.04 0.16"/></geometry>
    </visual>
  </link>
  <joint name="left_knee" type="revolute">
    <parent link="left_thigh"/><child link="left_shank"/>
    <origin xyz="0 0 -0.16" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="2.0" velocity="10.0"/>
    <dynamics damping="0.0005" friction="0.002"/>
  </joint>

  <link name="left_foot">
    <inertial>
      <origin xyz="0.03 0 -0.03" rpy="0 0 0"/>
      <mass value="0.20"/>
      <inertia ixx="1.13333e-4" ixy="0" ixz="0" iyy="4.33333e-4" iyz="0" izz="5.33333e-4"/>
    </inertial>
    <visual name="sole">
      <origin xyz="0.03 0 -0.038" rpy="0 0 0"/>
      <geometry><box size="0.16 0.08 0.004"/></geometry>
    </visual>
  </link>
  <joint name="left_ankle" type="revolute">
    <parent link="left_shank"/><child link="left_foot"/>
    <origin xyz="0 0 -0.16" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="2.0" velocity="10.0"/>
    <dynamics damping="0.0005" friction="0.004"/>
  </joint>

  <link name="left_corner_0"/>
  <link name="left_corner_1"/>
  <link name="left_corner_2"/>
  <link name="left_corner_3"/>
  <joint name="left_corner_0_joint" type="fixed">
    <parent link="left_foot"/><child link="left_corner_0"/>
    <origin xyz="-0.045 0.035 -0.04" rpy="0 0 0"/>
  </joint>
  <joint name="left_corner_1_joint" type="fixed">
    <parent link="left_foot"/><child link="left_corner_1"/>
    <origin xyz="-0.045 -0.035 -0.04" rpy="0 0 0"/>
  </joint>
  <joint name="left_corner_2_joint" type="fixed">
    <parent link="left_foot"/><child link="left_corner_2"/>
    <origin xyz="0.105 0.035 -0.04" rpy="0 0 0"/>
  </joint>
  <joint name="left_corner_3_joint" type="fixed">
    <parent link="left_foot"/><child link="left_corner_3"/>
    <origin xyz="0.105 -0.035 -0.04" rpy="0 0 0"/>
  </joint>

  <!-- Right leg (-y): the left leg mirrored in y. -->
  <link name="right_thigh">
    <inertial>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <mass value="0.30"/>
      <inertia ixx="6.8e-4" ixy="0" ixz="0" iyy="6.625e-4" iyz="0" izz="6.25e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><box size="0.03 0.04 0.16"/></geometry>
    </visual>
  </link>
  <joint name="right_hip" type="revolute">
    <parent link="pelvis"/><child link="right_thigh"/>
    <origin xyz="0 -0.06 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="2.0" velocity="10.0"/>
    <dynamics damping="0.0005" friction="0.002"/>
  </joint>

  <link name="right_shank">
    <inertial>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="5.66667e-4" ixy="0" ixz="0" iyy="5.52083e-4" iyz="0" izz="5.20833e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><box size="0.03 0.04 0.16"/></geometry>
    </visual>
  </link>
  <joint name="right_knee" type="revolute">
    <parent link="right_thigh"/><child link="right_shank"/>
    <origin xyz="0 0 -0.16" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="2.0" velocity="10.0"/>
    <dynamics damping="0.0005" friction="0.002"/>
  </joint>

  <link name="right_foot">
    <inertial>
      <origin xyz="0.03 0 -0.03" rpy="0 0 0"/>
      <mass value="0.20"/>
      <inertia ixx="1.13333e-4" ixy="0" ixz="0" iyy="4.33333e-4" iyz="0" izz="5.33333e-4"/>
    </inertial>
    <visual name="sole">
      <origin xyz="0.03 0 -0.038" rpy="0 0 0"/>
      <geometry><box size="0.16 0.08 0.004"/></geometry>
    </visual>
  </link>
  <joint name="right_ankle" type="revolute">
    <parent link="right_shank"/><child link="right_foot"/>
    <origin xyz="0 0 -0.16" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="2.0" velocity="10.0"/>
    <dynamics damping="0.0005" friction="0.004"/>
  </joint>

  <link name="right_corner_0"/>
  <link name="right_corner_1"/>
  <link name="right_corner_2"/>
  <link name="right_corner_3"/>
  <joint name="right_corner_0_joint" type="fixed">
    <parent link="right_foot"/><child link="right_corner_0"/>
    <origin xyz="-0.045 0.035 -0.04" rpy="0 0 0"/>
  </joint>
  <joint name="right_corner_1_joint" type="fixed">
    <parent link="right_foot"/><child link="right_corner_1"/>
    <origin xyz="-0.045 -0.035 -0.04" rpy="0 0 0"/>
  </joint>
  <joint name="right_corner_2_joint" type="fixed">
    <parent link="right_foot"/><child link="right_corner_2"/>
    <origin xyz="0.105 0.035 -0.04" rpy="0 0 0"/>
  </joint>
  <joint name="right_corner_3_joint" type="fixed">
    <parent link="right_foot"/><child link="right_corner_3"/>
    <origin xyz="0.105 -0.035 -0.04" rpy="0 0 0"/>
  </joint>
</robot>
