<?xml version="1.0"?>
<!-- tripod: synthetic three-legged robot for MS-HGNN (C3 test case). A disc base with three identical
     3-DOF legs L0, L1, L2 whose hips sit 120 degrees apart; leg Lk is built in a frame rotated about z
     by 2*pi*k/3 (the rpy of Lk_haa), everything below that joint is identical for the three legs, so the
     rotation Rz(120 deg) with L0->L1->L2->L0 and all joint signs +1 is an exact symmetry.
     Total mass 3.0 kg (base 1.5 kg, each leg 0.5 kg). See ../NOTES.md. -->
<robot name="tripod">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0056" ixy="0" ixz="0" iyy="0.0056" iyz="0" izz="0.0108"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.04"/></geometry>
    </collision>
  </link>
  <!-- L0 leg: hip at angle 2*pi*0/3 -->
  <joint name="L0_haa" type="revolute">
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="L0_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="6" velocity="20"/>
  </joint>
  <link name="L0_hip">
    <inertial>
      <origin xyz="0.025 0.005 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.00012" ixy="0.00001" ixz="0" iyy="0.00016" iyz="0" izz="0.00015"/>
    </inertial>
  </link>
  <joint name="L0_hfe" type="revolute">
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <parent link="L0_hip"/>
    <child link="L0_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="6" velocity="20"/>
  </joint>
  <link name="L0_thigh">
    <inertial>
      <origin xyz="0.002 0.004 -0.06" rpy="0 0 0"/>
      <mass value="0.18"/>
      <inertia ixx="0.00045" ixy="0" ixz="0.00001" iyy="0.00046" iyz="0.000008" izz="0.00003"/>
    </inertial>
  </link>
  <joint name="L0_kfe" type="revolute">
    <origin xyz="0 0 -0.15" rpy="0 0 0"/>
    <parent link="L0_thigh"/>
    <child link="L0_shank"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="0.1" effort="6" velocity="20"/>
  </joint>
  <link name="L0_shank">
    <inertial>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="0.00015" ixy="0" ixz="0.000002" iyy="0.00015" iyz="0" izz="0.000004"/>
    </inertial>
  </link>
  <joint name="L0_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.15" rpy="0 0 0"/>
    <parent link="L0_shank"/>
    <child link="L0_foot"/>
  </joint>
  <link name="L0_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="0.0000036" ixy="0" ixz="0" iyy="0.0000036" iyz="0" izz="0.0000036"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
    </collision>
  </link>
  <!-- L1 leg: hip at angle 2*pi*1/3 -->
  <joint name="L1_haa" type="revolute">
    <origin xyz="-0.05 0.086602540378443865 0" rpy="0 0 2.0943951023931953"/>
    <parent link="base"/>
    <child link="L1_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="6" velocity="20"/>
  </joint>
  <link name="L1_hip">
    <inertial>
      <origin xyz="0.025 0.005 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.00012" ixy="0.00001" ixz="0" iyy="0.00016" iyz="0" izz="0.00015"/>
    </inertial>
  </link>
  <joint name="L1_hfe" type="revolute">
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <parent link="L1_hip"/>
    <child link="L1_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="6" velocity="20"/>
  </joint>
  <link name="L1_thigh">
    <inertial>
      <origin xyz="0.002 0.004 -0.06" rpy="0 0 0"/>
      <mass value="0.18"/>
      <inertia ixx="0.00045" ixy="0" ixz="0.00001" iyy="0.00046" iyz="0.000008" izz="0.00003"/>
    </inertial>
  </link>
  <joint name="L1_kfe" type="revolute">
    <origin xyz="0 0 -0.15" rpy="0 0 0"/>
    <parent link="L1_thigh"/>
    <child link="L1_shank"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="0.1" effort="6" velocity="20"/>
  </joint>
  <link name="L1_shank">
    <inertial>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="0.00015" ixy="0" ixz="0.000002" iyy="0.00015" iyz="0" izz="0.000004"/>
    </inertial>
  </link>
  <joint name="L1_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.15" rpy="0 0 0"/>
    <parent link="L1_shank"/>
    <child link="L1_foot"/>
  </joint>
  <link name="L1_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="0.0000036" ixy="0" ixz="0" iyy="0.0000036" iyz="0" izz="0.0000036"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
    </collision>
  </link>
  <!-- L2 leg: hip at angle 2*pi*2/3 -->
  <joint name="L2_haa" type="revolute">
    <origin xyz="-0.05 -0.086602540378443865 0" rpy="0 0 4.1887902047863905"/>
    <parent link="base"/>
    <child link="L2_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="6" velocity="20"/>
  </joint>
  <link name="L2_hip">
    <inertial>
      <origin xyz="0.025 0.005 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.00012" ixy="0.00001" ixz="0" iyy="0.00016" iyz="0" izz="0.00015"/>
    </inertial>
  </link>
  <joint name="L2_hfe" type="revolute">
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <parent link="L2_hip"/>
    <child link="L2_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="6" velocity="20"/>
  </joint>
  <link name="L2_thigh">
    <inertial>
      <origin xyz="0.002 0.004 -0.06" rpy="0 0 0"/>
      <mass value="0.18"/>
      <inertia ixx="0.00045" ixy="0" ixz="0.00001" iyy="0.00046" iyz="0.000008" izz="0.00003"/>
    </inertial>
  </link>
  <joint name="L2_kfe" type="revolute">
    <origin xyz="0 0 -0.15" rpy="0 0 0"/>
    <parent link="L2_thigh"/>
    <child link="L2_shank"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="0.1" effort="6" velocity="20"/>
  </joint>
  <link name="L2_shank">
    <inertial>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="0.00015" ixy="0" ixz="0.000002" iyy="0.00015" iyz="0" izz="0.000004"/>
    </inertial>
  </link>
  <joint name="L2_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.15" rpy="0 0 0"/>
    <parent link="L2_shank"/>
    <child link="L2_foot"/>
  </joint>
  <link name="L2_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="0.0000036" ixy="0" ixz="0" iyy="0.0000036" iyz="0" izz="0.0000036"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
    </collision>
  </link>
</robot>
