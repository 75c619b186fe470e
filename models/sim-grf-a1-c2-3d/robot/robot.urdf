<?xml version="1.0"?>
<!-- a1: minimal description for MS-HGNN (kinematics and inertia only), derived from
     a1.urdf and mirror-averaged so that it is exactly symmetric; see ../NOTES.md. -->
<robot name="a1">
  <link name="trunk">
    <inertial>
      <origin xyz="0 0 -0.0005" rpy="0 0 0"/>
      <mass value="6"/>
      <inertia ixx="0.0158533" ixy="0" ixz="-0.0000611" iyy="0.0377999" iyz="0" izz="0.0456542"/>
    </inertial>
  </link>
  <!-- FL leg -->
  <joint name="FL_hip_joint" type="revolute">
    <origin xyz="0.1805 0.047 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="FL_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.802851455917" upper="0.802851455917" effort="33.5" velocity="21"/>
  </joint>
  <link name="FL_hip">
    <inertial>
      <origin xyz="-0.003875 0.001622 0.000042" rpy="0 0 0"/>
      <mass value="0.595"/>
      <inertia ixx="0.000402747" ixy="-0.000008709" ixz="-0.000000297" iyy="0.000691123" iyz="-0.000000545" izz="0.000487919"/>
    </inertial>
  </link>
  <joint name="FL_thigh_joint" type="revolute">
    <origin xyz="0 0.0838 0" rpy="0 0 0"/>
    <parent link="FL_hip"/>
    <child link="FL_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0471975512" upper="4.18879020479" effort="33.5" velocity="21"/>
  </joint>
  <link name="FL_thigh">
    <inertial>
      <origin xyz="-0.003574 -0.019529 -0.030323" rpy="0 0 0"/>
      <mass value="0.888"/>
      <inertia ixx="0.005251806" ixy="-0.000002168" ixz="0.000346889" iyy="0.005000475" iyz="-0.000028174" izz="0.0011102"/>
    </inertial>
  </link>
  <joint name="FL_calf_joint" type="revolute">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <parent link="FL_thigh"/>
    <child link="FL_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.69653369433" upper="-0.916297857297" effort="33.5" velocity="21"/>
  </joint>
  <link name="FL_calf">
    <inertial>
      <origin xyz="0.007105 0 -0.096933" rpy="0 0 0"/>
      <mass value="0.151"/>
      <inertia ixx="0.002344758" ixy="0" ixz="-0.000141275" iyy="0.002360755" iyz="0" izz="0.000031158"/>
    </inertial>
  </link>
  <joint name="FL_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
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
    <origin xyz="0.1805 -0.047 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="FR_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.802851455917" upper="0.802851455917" effort="33.5" velocity="21"/>
  </joint>
  <link name="FR_hip">
    <inertial>
      <origin xyz="-0.003875 -0.001622 0.000042" rpy="0 0 0"/>
      <mass value="0.595"/>
      <inertia ixx="0.000402747" ixy="0.000008709" ixz="-0.000000297" iyy="0.000691123" iyz="0.000000545" izz="0.000487919"/>
    </inertial>
  </link>
  <joint name="FR_thigh_joint" type="revolute">
    <origin xyz="0 -0.0838 0" rpy="0 0 0"/>
    <parent link="FR_hip"/>
    <child link="FR_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0471975512" upper="4.18879020479" effort="33.5" velocity="21"/>
  </joint>
  <link name="FR_thigh">
    <inertial>
      <origin xyz="-0.003574 0.019529 -0.030323" rpy="0 0 0"/>
      <mass value="0.888"/>
      <inertia ixx="0.005251806" ixy="0.000002168" ixz="0.000346889" iyy="0.005000475" iyz="0.000028174" izz="0.0011102"/>
    </inertial>
  </link>
  <joint name="FR_calf_joint" type="revolute">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <parent link="FR_thigh"/>
    <child link="FR_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.69653369433" upper="-0.916297857297" effort="33.5" velocity="21"/>
  </joint>
  <link name="FR_calf">
    <inertial>
      <origin xyz="0.007105 0 -0.096933" rpy="0 0 0"/>
      <mass value="0.151"/>
      <inertia ixx="0.002344758" ixy="0" ixz="-0.000141275" iyy="0.002360755" iyz="0" izz="0.000031158"/>
    </inertial>
  </link>
  <joint name="FR_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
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
    <origin xyz="-0.1805 0.047 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="RL_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.802851455917" upper="0.802851455917" effort="33.5" velocity="21"/>
  </joint>
  <link name="RL_hip">
    <inertial>
      <origin xyz="0.003875 0.001622 0.000042" rpy="0 0 0"/>
      <mass value="0.595"/>
      <inertia ixx="0.000402747" ixy="0.000008709" ixz="0.000000297" iyy="0.000691123" iyz="-0.000000545" izz="0.000487919"/>
    </inertial>
  </link>
  <joint name="RL_thigh_joint" type="revolute">
    <origin xyz="0 0.0838 0" rpy="0 0 0"/>
    <parent link="RL_hip"/>
    <child link="RL_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0471975512" upper="4.18879020479" effort="33.5" velocity="21"/>
  </joint>
  <link name="RL_thigh">
    <inertial>
      <origin xyz="-0.003574 -0.019529 -0.030323" rpy="0 0 0"/>
      <mass value="0.888"/>
      <inertia ixx="0.005251806" ixy="-0.000002168" ixz="0.000346889" iyy="0.005000475" iyz="-0.000028174" izz="0.0011102"/>
    </inertial>
  </link>
  <joint name="RL_calf_joint" type="revolute">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <parent link="RL_thigh"/>
    <child link="RL_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.69653369433" upper="-0.916297857297" effort="33.5" velocity="21"/>
  </joint>
  <link name="RL_calf">
    <inertial>
      <origin xyz="0.007105 0 -0.096933" rpy="0 0 0"/>
      <mass value="0.151"/>
      <inertia ixx="0.002344758" ixy="0" ixz="-0.000141275" iyy="0.002360755" iyz="0" izz="0.000031158"/>
    </inertial>
  </link>
  <joint name="RL_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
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
    <origin xyz="-0.1805 -0.047 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="RR_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.802851455917" upper="0.802851455917" effort="33.5" velocity="21"/>
  </joint>
  <link name="RR_hip">
    <inertial>
      <origin xyz="0.003875 -0.001622 0.000042" rpy="0 0 0"/>
      <mass value="0.595"/>
      <inertia ixx="0.000402747" ixy="-0.000008709" ixz="0.000000297" iyy="0.000691123" iyz="0.000000545" izz="0.000487919"/>
    </inertial>
  </link>
  <joint name="RR_thigh_joint" type="revolute">
    <origin xyz="0 -0.0838 0" rpy="0 0 0"/>
    <parent link="RR_hip"/>
    <child link="RR_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0471975512" upper="4.18879020479" effort="33.5" velocity="21"/>
  </joint>
  <link name="RR_thigh">
    <inertial>
      <origin xyz="-0.003574 0.019529 -0.030323" rpy="0 0 0"/>
      <mass value="0.888"/>
      <inertia ixx="0.005251806" ixy="0.000002168" ixz="0.000346889" iyy="0.005000475" iyz="0.000028174" izz="0.0011102"/>
    </inertial>
  </link>
  <joint name="RR_calf_joint" type="revolute">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <parent link="RR_thigh"/>
    <child link="RR_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.69653369433" upper="-0.916297857297" effort="33.5" velocity="21"/>
  </joint>
  <link name="RR_calf">
    <inertial>
      <origin xyz="0.007105 0 -0.096933" rpy="0 0 0"/>
      <mass value="0.151"/>
      <inertia ixx="0.002344758" ixy="0" ixz="-0.000141275" iyy="0.002360755" iyz="0" izz="0.000031158"/>
    </inertial>
  </link>
  <joint name="RR_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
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
