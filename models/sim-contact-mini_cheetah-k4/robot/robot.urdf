<?xml version="1.0"?>
<!-- mini_cheetah: minimal description for MS-HGNN (kinematics and inertia only), derived from
     mini_cheetah.urdf and mirror-averaged so that it is exactly symmetric; see ../NOTES.md.
     The trunk inertial is NOT from the real file (there the trunk is massless: its trunk_interia link
     is commented out); it is the MIT Cheetah-Software Mini-Cheetah body: 3.3 kg, CoM 0,
     diag(0.011253, 0.036203, 0.042673) kg m^2. -->
<robot name="mini_cheetah">
  <link name="trunk">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3.3"/>
      <inertia ixx="0.011253" ixy="0" ixz="0" iyy="0.036203" iyz="0" izz="0.042673"/>
    </inertial>
  </link>
  <!-- FL leg -->
  <joint name="FL_hip_joint" type="revolute">
    <origin xyz="0.196 0.049664 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="FL_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.872664625997" upper="1.0471975512" effort="20" velocity="10.6"/>
  </joint>
  <link name="FL_hip">
    <inertial>
      <origin xyz="0 -0.036 0" rpy="0 0 0"/>
      <mass value="0.57"/>
      <inertia ixx="0.0007148275" ixy="0" ixz="0" iyy="0.0007955775" iyz="0" izz="0.00068875"/>
    </inertial>
  </link>
  <joint name="FL_thigh_joint" type="revolute">
    <origin xyz="0 0.077476 0" rpy="0 0 0"/>
    <parent link="FL_hip"/>
    <child link="FL_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.523598775598" upper="3.92699081699" effort="20" velocity="10.6"/>
  </joint>
  <link name="FL_thigh">
    <inertial>
      <origin xyz="0 -0.016 -0.11" rpy="0 0 0"/>
      <mass value="0.634"/>
      <inertia ixx="0.00261820866667" ixy="0" ixz="0" iyy="0.00265482216667" iyz="0" izz="0.000158764166667"/>
    </inertial>
  </link>
  <joint name="FL_calf_joint" type="revolute">
    <origin xyz="0 0 -0.2115" rpy="0 0 0"/>
    <parent link="FL_thigh"/>
    <child link="FL_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159265359" upper="3.14159265359" effort="20" velocity="10.6"/>
  </joint>
  <link name="FL_calf">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.064"/>
      <inertia ixx="0.000214698666667" ixy="0" ixz="0" iyy="0.000214698666667" iyz="0" izz="0.00000273066666667"/>
    </inertial>
  </link>
  <joint name="FL_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.23039" rpy="0 0 0"/>
    <parent link="FL_calf"/>
    <child link="FL_foot"/>
  </joint>
  <link name="FL_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.000042135" ixy="0" ixz="0" iyy="0.000042135" iyz="0" izz="0.000042135"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
  </link>
  <!-- FR leg -->
  <joint name="FR_hip_joint" type="revolute">
    <origin xyz="0.196 -0.049664 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="FR_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.0471975512" upper="0.872664625997" effort="20" velocity="10.6"/>
  </joint>
  <link name="FR_hip">
    <inertial>
      <origin xyz="0 0.036 0" rpy="0 0 0"/>
      <mass value="0.57"/>
      <inertia ixx="0.0007148275" ixy="0" ixz="0" iyy="0.0007955775" iyz="0" izz="0.00068875"/>
    </inertial>
  </link>
  <joint name="FR_thigh_joint" type="revolute">
    <origin xyz="0 -0.077476 0" rpy="0 0 0"/>
    <parent link="FR_hip"/>
    <child link="FR_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.523598775598" upper="3.92699081699" effort="20" velocity="10.6"/>
  </joint>
  <link name="FR_thigh">
    <inertial>
      <origin xyz="0 0.016 -0.11" rpy="0 0 0"/>
      <mass value="0.634"/>
      <inertia ixx="0.00261820866667" ixy="0" ixz="0" iyy="0.00265482216667" iyz="0" izz="0.000158764166667"/>
    </inertial>
  </link>
  <joint name="FR_calf_joint" type="revolute">
    <origin xyz="0 0 -0.2115" rpy="0 0 0"/>
    <parent link="FR_thigh"/>
    <child link="FR_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159265359" upper="3.14159265359" effort="20" velocity="10.6"/>
  </joint>
  <link name="FR_calf">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.064"/>
      <inertia ixx="0.000214698666667" ixy="0" ixz="0" iyy="0.000214698666667" iyz="0" izz="0.00000273066666667"/>
    </inertial>
  </link>
  <joint name="FR_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.23039" rpy="0 0 0"/>
    <parent link="FR_calf"/>
    <child link="FR_foot"/>
  </joint>
  <link name="FR_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.000042135" ixy="0" ixz="0" iyy="0.000042135" iyz="0" izz="0.000042135"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
  </link>
  <!-- RL leg -->
  <joint name="RL_hip_joint" type="revolute">
    <origin xyz="-0.196 0.049664 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="RL_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.872664625997" upper="1.0471975512" effort="20" velocity="10.6"/>
  </joint>
  <link name="RL_hip">
    <inertial>
      <origin xyz="0 -0.036 0" rpy="0 0 0"/>
      <mass value="0.57"/>
      <inertia ixx="0.0007148275" ixy="0" ixz="0" iyy="0.0007955775" iyz="0" izz="0.00068875"/>
    </inertial>
  </link>
  <joint name="RL_thigh_joint" type="revolute">
    <origin xyz="0 0.077476 0" rpy="0 0 0"/>
    <parent link="RL_hip"/>
    <child link="RL_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.523598775598" upper="3.92699081699" effort="20" velocity="10.6"/>
  </joint>
  <link name="RL_thigh">
    <inertial>
      <origin xyz="0 -0.016 -0.11" rpy="0 0 0"/>
      <mass value="0.634"/>
      <inertia ixx="0.00261820866667" ixy="0" ixz="0" iyy="0.00265482216667" iyz="0" izz="0.000158764166667"/>
    </inertial>
  </link>
  <joint name="RL_calf_joint" type="revolute">
    <origin xyz="0 0 -0.2115" rpy="0 0 0"/>
    <parent link="RL_thigh"/>
    <child link="RL_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159265359" upper="3.14159265359" effort="20" velocity="10.6"/>
  </joint>
  <link name="RL_calf">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.064"/>
      <inertia ixx="0.000214698666667" ixy="0" ixz="0" iyy="0.000214698666667" iyz="0" izz="0.00000273066666667"/>
    </inertial>
  </link>
  <joint name="RL_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.23039" rpy="0 0 0"/>
    <parent link="RL_calf"/>
    <child link="RL_foot"/>
  </joint>
  <link name="RL_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.000042135" ixy="0" ixz="0" iyy="0.000042135" iyz="0" izz="0.000042135"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
  </link>
  <!-- RR leg -->
  <joint name="RR_hip_joint" type="revolute">
    <origin xyz="-0.196 -0.049664 0" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="RR_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.0471975512" upper="0.872664625997" effort="20" velocity="10.6"/>
  </joint>
  <link name="RR_hip">
    <inertial>
      <origin xyz="0 0.036 0" rpy="0 0 0"/>
      <mass value="0.57"/>
      <inertia ixx="0.0007148275" ixy="0" ixz="0" iyy="0.0007955775" iyz="0" izz="0.00068875"/>
    </inertial>
  </link>
  <joint name="RR_thigh_joint" type="revolute">
    <origin xyz="0 -0.077476 0" rpy="0 0 0"/>
    <parent link="RR_hip"/>
    <child link="RR_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.523598775598" upper="3.92699081699" effort="20" velocity="10.6"/>
  </joint>
  <link name="RR_thigh">
    <inertial>
      <origin xyz="0 0.016 -0.11" rpy="0 0 0"/>
      <mass value="0.634"/>
      <inertia ixx="0.00261820866667" ixy="0" ixz="0" iyy="0.00265482216667" iyz="0" izz="0.000158764166667"/>
    </inertial>
  </link>
  <joint name="RR_calf_joint" type="revolute">
    <origin xyz="0 0 -0.2115" rpy="0 0 0"/>
    <parent link="RR_thigh"/>
    <child link="RR_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159265359" upper="3.14159265359" effort="20" velocity="10.6"/>
  </joint>
  <link name="RR_calf">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.064"/>
      <inertia ixx="0.000214698666667" ixy="0" ixz="0" iyy="0.000214698666667" iyz="0" izz="0.00000273066666667"/>
    </inertial>
  </link>
  <joint name="RR_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.23039" rpy="0 0 0"/>
    <parent link="RR_calf"/>
    <child link="RR_foot"/>
  </joint>
  <link name="RR_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.000042135" ixy="0" ixz="0" iyy="0.000042135" iyz="0" izz="0.000042135"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
  </link>
</robot>
