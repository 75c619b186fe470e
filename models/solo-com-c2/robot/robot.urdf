<?xml version="1.0"?>
<!-- solo: minimal description for MS-HGNN (kinematics and inertia only), derived from
     solo12.urdf and mirror-averaged so that it is exactly symmetric; see ../NOTES.md. -->
<robot name="solo">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.16115091"/>
      <inertia ixx="0.00578574" ixy="0" ixz="0" iyy="0.01938108" iyz="0" izz="0.02476124"/>
    </inertial>
  </link>
  <!-- FL leg -->
  <joint name="FL_HAA" type="revolute">
    <origin xyz="0.1946 0.0875 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="FL_SHOULDER"/>
    <axis xyz="1 0 0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="1000"/>
  </joint>
  <link name="FL_SHOULDER">
    <inertial>
      <origin xyz="-0.078707 0.01 0" rpy="0 0 0"/>
      <mass value="0.14853845"/>
      <inertia ixx="0.00003024" ixy="0" ixz="0" iyy="0.00041193" iyz="0" izz="0.00041107"/>
    </inertial>
  </link>
  <joint name="FL_HFE" type="revolute">
    <origin xyz="0 0.014 0" rpy="0 0 0"/>
    <parent link="FL_SHOULDER"/>
    <child link="FL_UPPER_LEG"/>
    <axis xyz="0 1 0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="1000"/>
  </joint>
  <link name="FL_UPPER_LEG">
    <inertial>
      <origin xyz="0 0.01935853 -0.078707" rpy="0 0 0"/>
      <mass value="0.14853845"/>
      <inertia ixx="0.00041107" ixy="0" ixz="0" iyy="0.00041193" iyz="0.00004671" izz="0.00003024"/>
    </inertial>
  </link>
  <joint name="FL_KFE" type="revolute">
    <origin xyz="0 0.03745 -0.16" rpy="0 0 0"/>
    <parent link="FL_UPPER_LEG"/>
    <child link="FL_LOWER_LEG"/>
    <axis xyz="0 1 0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="1000"/>
  </joint>
  <link name="FL_LOWER_LEG">
    <inertial>
      <origin xyz="0 0.00787644 -0.08928215" rpy="0 0 0"/>
      <mass value="0.03070001"/>
      <inertia ixx="0.00012024" ixy="0" ixz="0" iyy="0.00012029" iyz="0.00000305" izz="0.00000216"/>
    </inertial>
  </link>
  <joint name="FL_ANKLE" type="fixed">
    <origin xyz="0 0.008 -0.16" rpy="0 0 0"/>
    <parent link="FL_LOWER_LEG"/>
    <child link="FL_FOOT"/>
  </joint>
  <link name="FL_FOOT">
    <inertial>
      <origin xyz="0 0 0.00035767" rpy="0 0 0"/>
      <mass value="0.00693606"/>
      <inertia ixx="0.00000057" ixy="0" ixz="0" iyy="0.00000084" iyz="0" izz="0.00000053"/>
    </inertial>
  </link>
  <!-- FR leg -->
  <joint name="FR_HAA" type="revolute">
    <origin xyz="0.1946 -0.0875 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="FR_SHOULDER"/>
    <axis xyz="1 0 0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="1000"/>
  </joint>
  <link name="FR_SHOULDER">
    <inertial>
      <origin xyz="-0.078707 -0.01 0" rpy="0 0 0"/>
      <mass value="0.14853845"/>
      <inertia ixx="0.00003024" ixy="0" ixz="0" iyy="0.00041193" iyz="0" izz="0.00041107"/>
    </inertial>
  </link>
  <joint name="FR_HFE" type="revolute">
    <origin xyz="0 -0.014 0" rpy="0 0 0"/>
    <parent link="FR_SHOULDER"/>
    <child link="FR_UPPER_LEG"/>
    <axis xyz="0 1 0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="1000"/>
  </joint>
  <link name="FR_UPPER_LEG">
    <inertial>
      <origin xyz="0 -0.01935853 -0.078707" rpy="0 0 0"/>
      <mass value="0.14853845"/>
      <inertia ixx="0.00041107" ixy="0" ixz="0" iyy="0.00041193" iyz="-0.00004671" izz="0.00003024"/>
    </inertial>
  </link>
  <joint name="FR_KFE" type="revolute">
    <origin xyz="0 -0.03745 -0.16" rpy="0 0 0"/>
    <parent link="FR_UPPER_LEG"/>
    <child link="FR_LOWER_LEG"/>
    <axis xyz="0 1 0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="1000"/>
  </joint>
  <link name="FR_LOWER_LEG">
    <inertial>
      <origin xyz="0 -0.00787644 -0.08928215" rpy="0 0 0"/>
      <mass value="0.03070001"/>
      <inertia ixx="0.00012024" ixy="0" ixz="0" iyy="0.00012029" iyz="-0.00000305" izz="0.00000216"/>
    </inertial>
  </link>
  <joint name="FR_ANKLE" type="fixed">
    <origin xyz="0 -0.008 -0.16" rpy="0 0 0"/>
    <parent link="FR_LOWER_LEG"/>
    <child link="FR_FOOT"/>
  </joint>
  <link name="FR_FOOT">
    <inertial>
      <origin xyz="0 0 0.00035767" rpy="0 0 0"/>
      <mass value="0.00693606"/>
      <inertia ixx="0.00000057" ixy="0" ixz="0" iyy="0.00000084" iyz="0" izz="0.00000053"/>
    </inertial>
  </link>
  <!-- HL leg -->
  <joint name="HL_HAA" type="revolute">
    <origin xyz="-0.1946 0.0875 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="HL_SHOULDER"/>
    <axis xyz="1 0 0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="1000"/>
  </joint>
  <link name="HL_SHOULDER">
    <inertial>
      <origin xyz="0.078707 0.01 0" rpy="0 0 0"/>
      <mass value="0.14853845"/>
      <inertia ixx="0.00003024" ixy="0" ixz="0" iyy="0.00041193" iyz="0" izz="0.00041107"/>
    </inertial>
  </link>
  <joint name="HL_HFE" type="revolute">
    <origin xyz="0 0.014 0" rpy="0 0 0"/>
    <parent link="HL_SHOULDER"/>
    <child link="HL_UPPER_LEG"/>
    <axis xyz="0 1 0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="1000"/>
  </joint>
  <link name="HL_UPPER_LEG">
    <inertial>
      <origin xyz="0 0.01935853 -0.078707" rpy="0 0 0"/>
      <mass value="0.14853845"/>
      <inertia ixx="0.00041107" ixy="0" ixz="0" iyy="0.00041193" iyz="0.00004671" izz="0.00003024"/>
    </inertial>
  </link>
  <joint name="HL_KFE" type="revolute">
    <origin xyz="0 0.03745 -0.16" rpy="0 0 0"/>
    <parent link="HL_UPPER_LEG"/>
    <child link="HL_LOWER_LEG"/>
    <axis xyz="0 1 0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="1000"/>
  </joint>
  <link name="HL_LOWER_LEG">
    <inertial>
      <origin xyz="0 0.00787644 -0.08928215" rpy="0 0 0"/>
      <mass value="0.03070001"/>
      <inertia ixx="0.00012024" ixy="0" ixz="0" iyy="0.00012029" iyz="0.00000305" izz="0.00000216"/>
    </inertial>
  </link>
  <joint name="HL_ANKLE" type="fixed">
    <origin xyz="0 0.008 -0.16" rpy="0 0 0"/>
    <parent link="HL_LOWER_LEG"/>
    <child link="HL_FOOT"/>
  </joint>
  <link name="HL_FOOT">
    <inertial>
      <origin xyz="0 0 0.00035767" rpy="0 0 0"/>
      <mass value="0.00693606"/>
      <inertia ixx="0.00000057" ixy="0" ixz="0" iyy="0.00000084" iyz="0" izz="0.00000053"/>
    </inertial>
  </link>
  <!-- HR leg -->
  <joint name="HR_HAA" type="revolute">
    <origin xyz="-0.1946 -0.0875 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="HR_SHOULDER"/>
    <axis xyz="1 0 0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="1000"/>
  </joint>
  <link name="HR_SHOULDER">
    <inertial>
      <origin xyz="0.078707 -0.01 0" rpy="0 0 0"/>
      <mass value="0.14853845"/>
      <inertia ixx="0.00003024" ixy="0" ixz="0" iyy="0.00041193" iyz="0" izz="0.00041107"/>
    </inertial>
  </link>
  <joint name="HR_HFE" type="revolute">
    <origin xyz="0 -0.014 0" rpy="0 0 0"/>
    <parent link="HR_SHOULDER"/>
    <child link="HR_UPPER_LEG"/>
    <axis xyz="0 1 0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="1000"/>
  </joint>
  <link name="HR_UPPER_LEG">
    <inertial>
      <origin xyz="0 -0.01935853 -0.078707" rpy="0 0 0"/>
      <mass value="0.14853845"/>
      <inertia ixx="0.00041107" ixy="0" ixz="0" iyy="0.00041193" iyz="-0.00004671" izz="0.00003024"/>
    </inertial>
  </link>
  <joint name="HR_KFE" type="revolute">
    <origin xyz="0 -0.03745 -0.16" rpy="0 0 0"/>
    <parent link="HR_UPPER_LEG"/>
    <child link="HR_LOWER_LEG"/>
    <axis xyz="0 1 0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="1000"/>
  </joint>
  <link name="HR_LOWER_LEG">
    <inertial>
      <origin xyz="0 -0.00787644 -0.08928215" rpy="0 0 0"/>
      <mass value="0.03070001"/>
      <inertia ixx="0.00012024" ixy="0" ixz="0" iyy="0.00012029" iyz="-0.00000305" izz="0.00000216"/>
    </inertial>
  </link>
  <joint name="HR_ANKLE" type="fixed">
    <origin xyz="0 -0.008 -0.16" rpy="0 0 0"/>
    <parent link="HR_LOWER_LEG"/>
    <child link="HR_FOOT"/>
  </joint>
  <link name="HR_FOOT">
    <inertial>
      <origin xyz="0 0 0.00035767" rpy="0 0 0"/>
      <mass value="0.00693606"/>
      <inertia ixx="0.00000057" ixy="0" ixz="0" iyy="0.00000084" iyz="0" izz="0.00000053"/>
    </inertial>
  </link>
</robot>
