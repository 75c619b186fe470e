<?xml version="1.0"?>
<!-- hexapod: a six-legged robot for MS-HGNN's "adding a robot" path (mshgnn detect-symmetry).
     A box body 0.40 x 0.24 x 0.08 m (3.0 kg) with three legs a side: front and hind hips at
     x = +-0.18 m, y = +-0.12 m, the middle pair at x = 0, y = +-0.14 m (on the transversal plane, so
     the front-hind reflection carries each middle leg onto itself: K4 needs orbit completion).
     Each leg: coxa yaw (z), femur and tibia pitch about the leg's forward axis (x), all joint frames
     parallel to the body; coxa 0.08 kg, femur 0.15 kg (0.12 m), tibia 0.10 kg (0.15 m), foot 0.02 kg.
     Right legs are the left legs mirrored (y -> -y); inertias are those of boxes and a sphere.
     Total mass 5.1 kg. No meshes. -->
<robot name="hexapod">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.016" ixy="0" ixz="0" iyy="0.0416" iyz="0" izz="0.0544"/>
    </inertial>
  </link>
  <!-- LF leg -->
  <joint name="LF_coxa_joint" type="revolute">
    <origin xyz="0.18 0.12 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="LF_coxa"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="8" velocity="8"/>
  </joint>
  <link name="LF_coxa">
    <inertial>
      <origin xyz="0 0.03 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="3.4667e-05" ixy="0" ixz="0" iyy="2.1333e-05" iyz="0" izz="3.4667e-05"/>
    </inertial>
  </link>
  <joint name="LF_femur_joint" type="revolute">
    <origin xyz="0 0.06 0" rpy="0 0 0"/>
    <parent link="LF_coxa"/>
    <child link="LF_femur"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2" upper="1.2" effort="8" velocity="8"/>
  </joint>
  <link name="LF_femur">
    <inertial>
      <origin xyz="0 0.06 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="1.9125e-04" ixy="0" ixz="0" iyy="2.25e-05" iyz="0" izz="1.9125e-04"/>
    </inertial>
  </link>
  <joint name="LF_tibia_joint" type="revolute">
    <origin xyz="0 0.12 0" rpy="0 0 0"/>
    <parent link="LF_femur"/>
    <child link="LF_tibia"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.6" upper="1.6" effort="8" velocity="8"/>
  </joint>
  <link name="LF_tibia">
    <inertial>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <mass value="0.10"/>
      <inertia ixx="1.9271e-04" ixy="0" ixz="0" iyy="1.9271e-04" iyz="0" izz="1.0417e-05"/>
    </inertial>
  </link>
  <joint name="LF_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.15" rpy="0 0 0"/>
    <parent link="LF_tibia"/>
    <child link="LF_foot"/>
  </joint>
  <link name="LF_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.8e-06" ixy="0" ixz="0" iyy="1.8e-06" iyz="0" izz="1.8e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
    </collision>
  </link>
  <!-- LM leg -->
  <joint name="LM_coxa_joint" type="revolute">
    <origin xyz="0 0.14 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="LM_coxa"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="8" velocity="8"/>
  </joint>
  <link name="LM_coxa">
    <inertial>
      <origin xyz="0 0.03 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="3.4667e-05" ixy="0" ixz="0" iyy="2.1333e-05" iyz="0" izz="3.4667e-05"/>
    </inertial>
  </link>
  <joint name="LM_femur_joint" type="revolute">
    <origin xyz="0 0.06 0" rpy="0 0 0"/>
    <parent link="LM_coxa"/>
    <child link="LM_femur"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2" upper="1.2" effort="8" velocity="8"/>
  </joint>
  <link name="LM_femur">
    <inertial>
      <origin xyz="0 0.06 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="1.9125e-04" ixy="0" ixz="0" iyy="2.25e-05" iyz="0" izz="1.9125e-04"/>
    </inertial>
  </link>
  <joint name="LM_tibia_joint" type="revolute">
    <origin xyz="0 0.12 0" rpy="0 0 0"/>
    <parent link="LM_femur"/>
    <child link="LM_tibia"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.6" upper="1.6" effort="8" velocity="8"/>
  </joint>
  <link name="LM_tibia">
    <inertial>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <mass value="0.10"/>
      <inertia ixx="1.9271e-04" ixy="0" ixz="0" iyy="1.9271e-04" iyz="0" izz="1.0417e-05"/>
    </inertial>
  </link>
  <joint name="LM_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.15" rpy="0 0 0"/>
    <parent link="LM_tibia"/>
    <child link="LM_foot"/>
  </joint>
  <link name="LM_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.8e-06" ixy="0" ixz="0" iyy="1.8e-06" iyz="0" izz="1.8e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
    </collision>
  </link>
  <!-- LH leg -->
  <joint name="LH_coxa_joint" type="revolute">
    <origin xyz="-0.18 0.12 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="LH_coxa"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="8" velocity="8"/>
  </joint>
  <link name="LH_coxa">
    <inertial>
      <origin xyz="0 0.03 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="3.4667e-05" ixy="0" ixz="0" iyy="2.1333e-05" iyz="0" izz="3.4667e-05"/>
    </inertial>
  </link>
  <joint name="LH_femur_joint" type="revolute">
    <origin xyz="0 0.06 0" rpy="0 0 0"/>
    <parent link="LH_coxa"/>
    <child link="LH_femur"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2" upper="1.2" effort="8" velocity="8"/>
  </joint>
  <link name="LH_femur">
    <inertial>
      <origin xyz="0 0.06 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="1.9125e-04" ixy="0" ixz="0" iyy="2.25e-05" iyz="0" izz="1.9125e-04"/>
    </inertial>
  </link>
  <joint name="LH_tibia_joint" type="revolute">
    <origin xyz="0 0.12 0" rpy="0 0 0"/>
    <parent link="LH_femur"/>
    <child link="LH_tibia"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.6" upper="1.6" effort="8" velocity="8"/>
  </joint>
  <link name="LH_tibia">
    <inertial>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <mass value="0.10"/>
      <inertia ixx="1.9271e-04" ixy="0" ixz="0" iyy="1.9271e-04" iyz="0" izz="1.0417e-05"/>
    </inertial>
  </link>
  <joint name="LH_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.15" rpy="0 0 0"/>
    <parent link="LH_tibia"/>
    <child link="LH_foot"/>
  </joint>
  <link name="LH_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.8e-06" ixy="0" ixz="0" iyy="1.8e-06" iyz="0" izz="1.8e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
    </collision>
  </link>
  <!-- RF leg -->
  <joint name="RF_coxa_joint" type="revolute">
    <origin xyz="0.18 -0.12 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="RF_coxa"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="8" velocity="8"/>
  </joint>
  <link name="RF_coxa">
    <inertial>
      <origin xyz="0 -0.03 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="3.4667e-05" ixy="0" ixz="0" iyy="2.1333e-05" iyz="0" izz="3.4667e-05"/>
    </inertial>
  </link>
  <joint name="RF_femur_joint" type="revolute">
    <origin xyz="0 -0.06 0" rpy="0 0 0"/>
    <parent link="RF_coxa"/>
    <child link="RF_femur"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2" upper="1.2" effort="8" velocity="8"/>
  </joint>
  <link name="RF_femur">
    <inertial>
      <origin xyz="0 -0.06 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="1.9125e-04" ixy="0" ixz="0" iyy="2.25e-05" iyz="0" izz="1.9125e-04"/>
    </inertial>
  </link>
  <joint name="RF_tibia_joint" type="revolute">
    <origin xyz="0 -0.12 0" rpy="0 0 0"/>
    <parent link="RF_femur"/>
    <child link="RF_tibia"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.6" upper="1.6" effort="8" velocity="8"/>
  </joint>
  <link name="RF_tibia">
    <inertial>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <mass value="0.10"/>
      <inertia ixx="1.9271e-04" ixy="0" ixz="0" iyy="1.9271e-04" iyz="0" izz="1.0417e-05"/>
    </inertial>
  </link>
  <joint name="RF_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.15" rpy="0 0 0"/>
    <parent link="RF_tibia"/>
    <child link="RF_foot"/>
  </joint>
  <link name="RF_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.8e-06" ixy="0" ixz="0" iyy="1.8e-06" iyz="0" izz="1.8e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
    </collision>
  </link>
  <!-- RM leg -->
  <joint name="RM_coxa_joint" type="revolute">
    <origin xyz="0 -0.14 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="RM_coxa"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="8" velocity="8"/>
  </joint>
  <link name="RM_coxa">
    <inertial>
      <origin xyz="0 -0.03 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="3.4667e-05" ixy="0" ixz="0" iyy="2.1333e-05" iyz="0" izz="3.4667e-05"/>
    </inertial>
  </link>
  <joint name="RM_femur_joint" type="revolute">
    <origin xyz="0 -0.06 0" rpy="0 0 0"/>
    <parent link="RM_coxa"/>
    <child link="RM_femur"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2" upper="1.2" effort="8" velocity="8"/>
  </joint>
  <link name="RM_femur">
    <inertial>
      <origin xyz="0 -0.06 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="1.9125e-04" ixy="0" ixz="0" iyy="2.25e-05" iyz="0" izz="1.9125e-04"/>
    </inertial>
  </link>
  <joint name="RM_tibia_joint" type="revolute">
    <origin xyz="0 -0.12 0" rpy="0 0 0"/>
    <parent link="RM_femur"/>
    <child link="RM_tibia"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.6" upper="1.6" effort="8" velocity="8"/>
  </joint>
  <link name="RM_tibia">
    <inertial>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <mass value="0.10"/>
      <inertia ixx="1.9271e-04" ixy="0" ixz="0" iyy="1.9271e-04" iyz="0" izz="1.0417e-05"/>
    </inertial>
  </link>
  <joint name="RM_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.15" rpy="0 0 0"/>
    <parent link="RM_tibia"/>
    <child link="RM_foot"/>
  </joint>
  <link name="RM_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.8e-06" ixy="0" ixz="0" iyy="1.8e-06" iyz="0" izz="1.8e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
    </collision>
  </link>
  <!-- RH leg -->
  <joint name="RH_coxa_joint" type="revolute">
    <origin xyz="-0.18 -0.12 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="RH_coxa"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="8" velocity="8"/>
  </joint>
  <link name="RH_coxa">
    <inertial>
      <origin xyz="0 -0.03 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="3.4667e-05" ixy="0" ixz="0" iyy="2.1333e-05" iyz="0" izz="3.4667e-05"/>
    </inertial>
  </link>
  <joint name="RH_femur_joint" type="revolute">
    <origin xyz="0 -0.06 0" rpy="0 0 0"/>
    <parent link="RH_coxa"/>
    <child link="RH_femur"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2" upper="1.2" effort="8" velocity="8"/>
  </joint>
  <link name="RH_femur">
    <inertial>
      <origin xyz="0 -0.06 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="1.9125e-04" ixy="0" ixz="0" iyy="2.25e-05" iyz="0" izz="1.9125e-04"/>
    </inertial>
  </link>
  <joint name="RH_tibia_joint" type="revolute">
    <origin xyz="0 -0.12 0" rpy="0 0 0"/>
    <parent link="RH_femur"/>
    <child link="RH_tibia"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.6" upper="1.6" effort="8" velocity="8"/>
  </joint>
  <link name="RH_tibia">
    <inertial>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <mass value="0.10"/>
      <inertia ixx="1.9271e-04" ixy="0" ixz="0" iyy="1.9271e-04" iyz="0" izz="1.0417e-05"/>
    </inertial>
  </link>
  <joint name="RH_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.15" rpy="0 0 0"/>
    <parent link="RH_tibia"/>
    <child link="RH_foot"/>
  </joint>
  <link name="RH_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.8e-06" ixy="0" ixz="0" iyy="1.8e-06" iyz="0" izz="1.8e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
    </collision>
  </link>
</robot>
