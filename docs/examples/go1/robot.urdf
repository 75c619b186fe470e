<?xml version="1.0"?>
<!-- go1: minimal description of a Unitree Go1 for MS-HGNN (kinematics and inertia only), written
     for docs/adding-a-robot.md ("a Go1, end to end"); not a shipped robot.
     Values: Unitree's public description, github.com/unitreerobotics/unitree_ros,
     robots/go1_description (xacro/const.xacro, xacro/leg.xacro, urdf/go1.urdf): hip offsets
     (+-0.1881, +-0.04675, 0), thigh offset 0.08, thigh and calf lengths 0.213, link masses, centres
     of mass and inertias, the rotor bodies (0.089 kg each, on fixed joints, merged for dynamics),
     the joint limits, efforts and velocities, the 0.06 kg foot with its 0.02 m sphere.
     Changed so that it is exactly K4-symmetric (left/right and front/back), by averaging each body
     over its orbit under both mirror planes, as configs/robots/NOTES.md describes:
     - trunk: CoM (0.0223, 0.002, -0.0005) -> (0, 0, -0.0005); ixy, ixz, iyz -> 0;
     - thigh: CoM x -0.003342 -> 0 in all legs; ixy, ixz -> 0 (iyz kept, it mirrors left/right);
     - calf: CoM (0.006197, 0.001408, z) -> (0, 0, z) in all legs; ixy, ixz, iyz -> 0;
     - hip, rotors, foot and all joint origins: already mirror images, unchanged.
     The real Go1 is only left/right symmetric: with the published values `mshgnn detect-symmetry`
     accepts gs (defect 1.5e-2) and rejects the front/back reflection (0.36). Dropped: the root
     `base` and its fixed joint (trunk is the root), imu_link, meshes, visuals, collisions except the
     foot spheres, gazebo, transmissions, dynamics. Joint order FL, FR, RL, RR (the file: FR, FL, RR, RL).
     The thigh and calf limits are the same front and rear, so the joint-range box is not invariant
     under the front/back reflection (as for mini_cheetah); the dynamics and kinematics are. -->
<robot name="go1">
  <link name="trunk">
    <inertial>
      <origin xyz="0 0 -0.0005" rpy="0 0 0"/>
      <mass value="5.204"/>
      <inertia ixx="0.0168128557" ixy="0" ixz="0" iyy="0.063009565" iyz="0" izz="0.0716547275"/>
    </inertial>
  </link>
  <!-- FL leg -->
  <joint name="FL_hip_joint" type="revolute">
    <origin xyz="0.1881 0.04675 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="FL_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.863" upper="0.863" effort="23.7" velocity="30.1"/>
  </joint>
  <link name="FL_hip">
    <inertial>
      <origin xyz="-0.005657 -0.008752 -0.000102" rpy="0 0 0"/>
      <mass value="0.591"/>
      <inertia ixx="0.000334008405" ixy="-0.000010826066" ixz="0.000001290732" iyy="0.000619101213" iyz="0.000001643194" izz="0.00040057614"/>
    </inertial>
  </link>
  <joint name="FL_hip_rotor_joint" type="fixed">
    <origin xyz="0.11215 0.04675 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="FL_hip_rotor"/>
  </joint>
  <link name="FL_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000111842" ixy="0" ixz="0" iyy="0.000059647" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="FL_thigh_joint" type="revolute">
    <origin xyz="0 0.08 0" rpy="0 0 0"/>
    <parent link="FL_hip"/>
    <child link="FL_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.686" upper="4.501" effort="23.7" velocity="30.1"/>
  </joint>
  <link name="FL_thigh">
    <inertial>
      <origin xyz="0 -0.018054 -0.033451" rpy="0 0 0"/>
      <mass value="0.92"/>
      <inertia ixx="0.004431760472" ixy="0" ixz="0" iyy="0.004485671726" iyz="0.000572001265" izz="0.000740309489"/>
    </inertial>
  </link>
  <joint name="FL_thigh_rotor_joint" type="fixed">
    <origin xyz="0 -0.00015 0" rpy="0 0 0"/>
    <parent link="FL_hip"/>
    <child link="FL_thigh_rotor"/>
  </joint>
  <link name="FL_thigh_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000059647" ixy="0" ixz="0" iyy="0.000111842" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="FL_calf_joint" type="revolute">
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
    <parent link="FL_thigh"/>
    <child link="FL_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.818" upper="-0.888" effort="35.55" velocity="20.06"/>
  </joint>
  <link name="FL_calf">
    <inertial>
      <origin xyz="0 0 -0.116695" rpy="0 0 0"/>
      <mass value="0.135862"/>
      <inertia ixx="0.001088793059" ixy="0" ixz="0" iyy="0.001100428748" iyz="0" izz="0.000024787446"/>
    </inertial>
  </link>
  <joint name="FL_calf_rotor_joint" type="fixed">
    <origin xyz="0 -0.03235 0" rpy="0 0 0"/>
    <parent link="FL_thigh"/>
    <child link="FL_calf_rotor"/>
  </joint>
  <link name="FL_calf_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000059647" ixy="0" ixz="0" iyy="0.000111842" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="FL_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
    <parent link="FL_calf"/>
    <child link="FL_foot"/>
  </joint>
  <link name="FL_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="0.0000096" ixy="0" ixz="0" iyy="0.0000096" iyz="0" izz="0.0000096"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
  <!-- FR leg -->
  <joint name="FR_hip_joint" type="revolute">
    <origin xyz="0.1881 -0.04675 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="FR_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.863" upper="0.863" effort="23.7" velocity="30.1"/>
  </joint>
  <link name="FR_hip">
    <inertial>
      <origin xyz="-0.005657 0.008752 -0.000102" rpy="0 0 0"/>
      <mass value="0.591"/>
      <inertia ixx="0.000334008405" ixy="0.000010826066" ixz="0.000001290732" iyy="0.000619101213" iyz="-0.000001643194" izz="0.00040057614"/>
    </inertial>
  </link>
  <joint name="FR_hip_rotor_joint" type="fixed">
    <origin xyz="0.11215 -0.04675 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="FR_hip_rotor"/>
  </joint>
  <link name="FR_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000111842" ixy="0" ixz="0" iyy="0.000059647" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="FR_thigh_joint" type="revolute">
    <origin xyz="0 -0.08 0" rpy="0 0 0"/>
    <parent link="FR_hip"/>
    <child link="FR_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.686" upper="4.501" effort="23.7" velocity="30.1"/>
  </joint>
  <link name="FR_thigh">
    <inertial>
      <origin xyz="0 0.018054 -0.033451" rpy="0 0 0"/>
      <mass value="0.92"/>
      <inertia ixx="0.004431760472" ixy="0" ixz="0" iyy="0.004485671726" iyz="-0.000572001265" izz="0.000740309489"/>
    </inertial>
  </link>
  <joint name="FR_thigh_rotor_joint" type="fixed">
    <origin xyz="0 0.00015 0" rpy="0 0 0"/>
    <parent link="FR_hip"/>
    <child link="FR_thigh_rotor"/>
  </joint>
  <link name="FR_thigh_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000059647" ixy="0" ixz="0" iyy="0.000111842" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="FR_calf_joint" type="revolute">
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
    <parent link="FR_thigh"/>
    <child link="FR_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.818" upper="-0.888" effort="35.55" velocity="20.06"/>
  </joint>
  <link name="FR_calf">
    <inertial>
      <origin xyz="0 0 -0.116695" rpy="0 0 0"/>
      <mass value="0.135862"/>
      <inertia ixx="0.001088793059" ixy="0" ixz="0" iyy="0.001100428748" iyz="0" izz="0.000024787446"/>
    </inertial>
  </link>
  <joint name="FR_calf_rotor_joint" type="fixed">
    <origin xyz="0 0.03235 0" rpy="0 0 0"/>
    <parent link="FR_thigh"/>
    <child link="FR_calf_rotor"/>
  </joint>
  <link name="FR_calf_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000059647" ixy="0" ixz="0" iyy="0.000111842" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="FR_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
    <parent link="FR_calf"/>
    <child link="FR_foot"/>
  </joint>
  <link name="FR_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="0.0000096" ixy="0" ixz="0" iyy="0.0000096" iyz="0" izz="0.0000096"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
  <!-- RL leg -->
  <joint name="RL_hip_joint" type="revolute">
    <origin xyz="-0.1881 0.04675 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="RL_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.863" upper="0.863" effort="23.7" velocity="30.1"/>
  </joint>
  <link name="RL_hip">
    <inertial>
      <origin xyz="0.005657 -0.008752 -0.000102" rpy="0 0 0"/>
      <mass value="0.591"/>
      <inertia ixx="0.000334008405" ixy="0.000010826066" ixz="-0.000001290732" iyy="0.000619101213" iyz="0.000001643194" izz="0.00040057614"/>
    </inertial>
  </link>
  <joint name="RL_hip_rotor_joint" type="fixed">
    <origin xyz="-0.11215 0.04675 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="RL_hip_rotor"/>
  </joint>
  <link name="RL_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000111842" ixy="0" ixz="0" iyy="0.000059647" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="RL_thigh_joint" type="revolute">
    <origin xyz="0 0.08 0" rpy="0 0 0"/>
    <parent link="RL_hip"/>
    <child link="RL_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.686" upper="4.501" effort="23.7" velocity="30.1"/>
  </joint>
  <link name="RL_thigh">
    <inertial>
      <origin xyz="0 -0.018054 -0.033451" rpy="0 0 0"/>
      <mass value="0.92"/>
      <inertia ixx="0.004431760472" ixy="0" ixz="0" iyy="0.004485671726" iyz="0.000572001265" izz="0.000740309489"/>
    </inertial>
  </link>
  <joint name="RL_thigh_rotor_joint" type="fixed">
    <origin xyz="0 -0.00015 0" rpy="0 0 0"/>
    <parent link="RL_hip"/>
    <child link="RL_thigh_rotor"/>
  </joint>
  <link name="RL_thigh_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000059647" ixy="0" ixz="0" iyy="0.000111842" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="RL_calf_joint" type="revolute">
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
    <parent link="RL_thigh"/>
    <child link="RL_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.818" upper="-0.888" effort="35.55" velocity="20.06"/>
  </joint>
  <link name="RL_calf">
    <inertial>
      <origin xyz="0 0 -0.116695" rpy="0 0 0"/>
      <mass value="0.135862"/>
      <inertia ixx="0.001088793059" ixy="0" ixz="0" iyy="0.001100428748" iyz="0" izz="0.000024787446"/>
    </inertial>
  </link>
  <joint name="RL_calf_rotor_joint" type="fixed">
    <origin xyz="0 -0.03235 0" rpy="0 0 0"/>
    <parent link="RL_thigh"/>
    <child link="RL_calf_rotor"/>
  </joint>
  <link name="RL_calf_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000059647" ixy="0" ixz="0" iyy="0.000111842" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="RL_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
    <parent link="RL_calf"/>
    <child link="RL_foot"/>
  </joint>
  <link name="RL_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="0.0000096" ixy="0" ixz="0" iyy="0.0000096" iyz="0" izz="0.0000096"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
  <!-- RR leg -->
  <joint name="RR_hip_joint" type="revolute">
    <origin xyz="-0.1881 -0.04675 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="RR_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.863" upper="0.863" effort="23.7" velocity="30.1"/>
  </joint>
  <link name="RR_hip">
    <inertial>
      <origin xyz="0.005657 0.008752 -0.000102" rpy="0 0 0"/>
      <mass value="0.591"/>
      <inertia ixx="0.000334008405" ixy="-0.000010826066" ixz="-0.000001290732" iyy="0.000619101213" iyz="-0.000001643194" izz="0.00040057614"/>
    </inertial>
  </link>
  <joint name="RR_hip_rotor_joint" type="fixed">
    <origin xyz="-0.11215 -0.04675 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="RR_hip_rotor"/>
  </joint>
  <link name="RR_hip_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000111842" ixy="0" ixz="0" iyy="0.000059647" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="RR_thigh_joint" type="revolute">
    <origin xyz="0 -0.08 0" rpy="0 0 0"/>
    <parent link="RR_hip"/>
    <child link="RR_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.686" upper="4.501" effort="23.7" velocity="30.1"/>
  </joint>
  <link name="RR_thigh">
    <inertial>
      <origin xyz="0 0.018054 -0.033451" rpy="0 0 0"/>
      <mass value="0.92"/>
      <inertia ixx="0.004431760472" ixy="0" ixz="0" iyy="0.004485671726" iyz="-0.000572001265" izz="0.000740309489"/>
    </inertial>
  </link>
  <joint name="RR_thigh_rotor_joint" type="fixed">
    <origin xyz="0 0.00015 0" rpy="0 0 0"/>
    <parent link="RR_hip"/>
    <child link="RR_thigh_rotor"/>
  </joint>
  <link name="RR_thigh_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000059647" ixy="0" ixz="0" iyy="0.000111842" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="RR_calf_joint" type="revolute">
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
    <parent link="RR_thigh"/>
    <child link="RR_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.818" upper="-0.888" effort="35.55" velocity="20.06"/>
  </joint>
  <link name="RR_calf">
    <inertial>
      <origin xyz="0 0 -0.116695" rpy="0 0 0"/>
      <mass value="0.135862"/>
      <inertia ixx="0.001088793059" ixy="0" ixz="0" iyy="0.001100428748" iyz="0" izz="0.000024787446"/>
    </inertial>
  </link>
  <joint name="RR_calf_rotor_joint" type="fixed">
    <origin xyz="0 0.03235 0" rpy="0 0 0"/>
    <parent link="RR_thigh"/>
    <child link="RR_calf_rotor"/>
  </joint>
  <link name="RR_calf_rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.089"/>
      <inertia ixx="0.000059647" ixy="0" ixz="0" iyy="0.000111842" iyz="0" izz="0.000059647"/>
    </inertial>
  </link>
  <joint name="RR_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
    <parent link="RR_calf"/>
    <child link="RR_foot"/>
  </joint>
  <link name="RR_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="0.0000096" ixy="0" ixz="0" iyy="0.0000096" iyz="0" izz="0.0000096"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
</robot>
