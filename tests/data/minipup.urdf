<?xml version="1.0" encoding="utf-8"?>
<!-- minipup: a small 12-joint quadruped (2.05 kg), written by hand for the URDF import test.
     Hip roll (abduction) about the leg's x, hip pitch and knee about its y; the rear hips
     are mounted turned by 180 degrees about z, with mirrored axes.  Fixed joints: the IMU
     frame (no inertial), the battery (merged into the trunk), the feet (merged into the
     calves).  Meshes, materials, transmissions and Gazebo tags are there for realism: the
     import ignores them. -->
<robot name="minipup">
  <material name="grey"><color rgba="0.6 0.6 0.6 1"/></material>

  <link name="base_link">
    <visual>
      <geometry><mesh filename="package://minipup_description/meshes/trunk.stl" scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"/>
    </visual>
    <collision><geometry><box size="0.20 0.10 0.05"/></geometry></collision>
    <inertial>
      <origin xyz="0.005 0 0.002" rpy="0 0 0"/>
      <mass value="0.80"/>
      <inertia ixx="8.33e-4" ixy="0" ixz="1.0e-6" iyy="2.83e-3" iyz="0" izz="3.33e-3"/>
    </inertial>
  </link>

  <link name="imu_link"/>
  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/>
    <child link="imu_link"/>
    <origin xyz="0.02 0.0 0.03" rpy="3.14159265359 0 0"/>
  </joint>

  <link name="battery">
    <inertial>
      <origin xyz="0.005 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="6.51e-5" ixy="0" ixz="0" iyy="2.21e-4" iyz="0" izz="2.60e-4"/>
    </inertial>
  </link>
  <joint name="battery_mount" type="fixed">
    <origin xyz="-0.01 0 -0.035" rpy="0 0 1.5707963268"/>
    <parent link="base_link"/>
    <child link="battery"/>
  </joint>

  <!-- leg FL -->
  <joint name="FL_hip_roll" type="revolute">
    <origin xyz="0.085 0.045 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="FL_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="2.5" velocity="8.0"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <link name="FL_hip">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.02" length="0.03"/></geometry>
    </visual>
    <inertial>
      <origin xyz="0 0.015 0" rpy="0 1.5707963268 0"/>
      <mass value="0.06"/>
      <inertia ixx="1.05e-5" ixy="0" ixz="0" iyy="1.05e-5" iyz="0" izz="1.2e-5"/>
    </inertial>
  </link>
  <joint name="FL_hip_pitch" type="revolute">
    <origin xyz="0 0.030 0" rpy="0 0 0"/>
    <parent link="FL_hip"/>
    <child link="FL_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="2.0" effort="2.5" velocity="8.0"/>
  </joint>
  <link name="FL_thigh">
    <visual>
      <origin xyz="0 0 -0.04"/>
      <geometry><mesh filename="package://minipup_description/meshes/thigh.dae"/></geometry>
    </visual>
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0.1 0"/>
      <mass value="0.12"/>
      <inertia ixx="8.5e-5" ixy="0" ixz="0" iyy="8.7e-5" iyz="0" izz="1.0e-5"/>
    </inertial>
  </link>
  <joint name="FL_knee" type="revolute">
    <origin xyz="0 0 -0.08"/>
    <parent link="FL_thigh"/>
    <child link="FL_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="-0.3" effort="2.5" velocity="8.0"/>
  </joint>
  <link name="FL_calf">
    <inertial>
      <origin xyz="0 0 -0.035"/>
      <mass value="0.06"/>
      <inertia ixx="4.2e-5" ixy="0" ixz="0" iyy="4.2e-5" iyz="0" izz="2.7e-6"/>
    </inertial>
  </link>
  <joint name="FL_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.08" rpy="0 0 0"/>
    <parent link="FL_calf"/>
    <child link="FL_foot"/>
  </joint>
  <link name="FL_foot">
    <collision><geometry><sphere radius="0.012"/></geometry></collision>
    <inertial>
      <mass value="0.01"/>
      <inertia ixx="5.76e-7" ixy="0" ixz="0" iyy="5.76e-7" iyz="0" izz="5.76e-7"/>
    </inertial>
  </link>
  <transmission name="FL_knee_tran">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="FL_knee"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="FL_knee_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>

  <!-- leg FR -->
  <joint name="FR_hip_roll" type="revolute">
    <origin xyz="0.085 -0.045 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="FR_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="2.5" velocity="8.0"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <link name="FR_hip">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.02" length="0.03"/></geometry>
    </visual>
    <inertial>
      <origin xyz="0 -0.015 0" rpy="0 1.5707963268 0"/>
      <mass value="0.06"/>
      <inertia ixx="1.05e-5" ixy="0" ixz="0" iyy="1.05e-5" iyz="0" izz="1.2e-5"/>
    </inertial>
  </link>
  <joint name="FR_hip_pitch" type="revolute">
    <origin xyz="0 -0.030 0" rpy="0 0 0"/>
    <parent link="FR_hip"/>
    <child link="FR_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="2.0" effort="2.5" velocity="8.0"/>
  </joint>
  <link name="FR_thigh">
    <visual>
      <origin xyz="0 0 -0.04"/>
      <geometry><mesh filename="package://minipup_description/meshes/thigh.dae"/></geometry>
    </visual>
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0.1 0"/>
      <mass value="0.12"/>
      <inertia ixx="8.5e-5" ixy="0" ixz="0" iyy="8.7e-5" iyz="0" izz="1.0e-5"/>
    </inertial>
  </link>
  <joint name="FR_knee" type="revolute">
    <origin xyz="0 0 -0.08"/>
    <parent link="FR_thigh"/>
    <child link="FR_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="-0.3" effort="2.5" velocity="8.0"/>
  </joint>
  <link name="FR_calf">
    <inertial>
      <origin xyz="0 0 -0.035"/>
      <mass value="0.06"/>
      <inertia ixx="4.2e-5" ixy="0" ixz="0" iyy="4.2e-5" iyz="0" izz="2.7e-6"/>
    </inertial>
  </link>
  <joint name="FR_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.08" rpy="0 0 0"/>
    <parent link="FR_calf"/>
    <child link="FR_foot"/>
  </joint>
  <link name="FR_foot">
    <collision><geometry><sphere radius="0.012"/></geometry></collision>
    <inertial>
      <mass value="0.01"/>
      <inertia ixx="5.76e-7" ixy="0" ixz="0" iyy="5.76e-7" iyz="0" izz="5.76e-7"/>
    </inertial>
  </link>
  <transmission name="FR_knee_tran">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="FR_knee"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="FR_knee_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>

  <!-- leg RL -->
  <joint name="RL_hip_roll" type="revolute">
    <origin xyz="-0.085 0.045 0" rpy="0 0 3.14159265359"/>
    <parent link="base_link"/>
    <child link="RL_hip"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="2.5" velocity="8.0"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <link name="RL_hip">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.02" length="0.03"/></geometry>
    </visual>
    <inertial>
      <origin xyz="0 -0.015 0" rpy="0 1.5707963268 0"/>
      <mass value="0.06"/>
      <inertia ixx="1.05e-5" ixy="0" ixz="0" iyy="1.05e-5" iyz="0" izz="1.2e-5"/>
    </inertial>
  </link>
  <joint name="RL_hip_pitch" type="revolute">
    <origin xyz="0 -0.030 0" rpy="0 0 0"/>
    <parent link="RL_hip"/>
    <child link="RL_thigh"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.5" upper="2.0" effort="2.5" velocity="8.0"/>
  </joint>
  <link name="RL_thigh">
    <visual>
      <origin xyz="0 0 -0.04"/>
      <geometry><mesh filename="package://minipup_description/meshes/thigh.dae"/></geometry>
    </visual>
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0.1 0"/>
      <mass value="0.12"/>
      <inertia ixx="8.5e-5" ixy="0" ixz="0" iyy="8.7e-5" iyz="0" izz="1.0e-5"/>
    </inertial>
  </link>
  <joint name="RL_knee" type="revolute">
    <origin xyz="0 0 -0.08"/>
    <parent link="RL_thigh"/>
    <child link="RL_calf"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.6" upper="-0.3" effort="2.5" velocity="8.0"/>
  </joint>
  <link name="RL_calf">
    <inertial>
      <origin xyz="0 0 -0.035"/>
      <mass value="0.06"/>
      <inertia ixx="4.2e-5" ixy="0" ixz="0" iyy="4.2e-5" iyz="0" izz="2.7e-6"/>
    </inertial>
  </link>
  <joint name="RL_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.08" rpy="0 0 0"/>
    <parent link="RL_calf"/>
    <child link="RL_foot"/>
  </joint>
  <link name="RL_foot">
    <collision><geometry><sphere radius="0.012"/></geometry></collision>
    <inertial>
      <mass value="0.01"/>
      <inertia ixx="5.76e-7" ixy="0" ixz="0" iyy="5.76e-7" iyz="0" izz="5.76e-7"/>
    </inertial>
  </link>
  <transmission name="RL_knee_tran">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RL_knee"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="RL_knee_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>

  <!-- leg RR -->
  <joint name="RR_hip_roll" type="revolute">
    <origin xyz="-0.085 -0.045 0" rpy="0 0 3.14159265359"/>
    <parent link="base_link"/>
    <child link="RR_hip"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="2.5" velocity="8.0"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <link name="RR_hip">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.02" length="0.03"/></geometry>
    </visual>
    <inertial>
      <origin xyz="0 0.015 0" rpy="0 1.5707963268 0"/>
      <mass value="0.06"/>
      <inertia ixx="1.05e-5" ixy="0" ixz="0" iyy="1.05e-5" iyz="0" izz="1.2e-5"/>
    </inertial>
  </link>
  <joint name="RR_hip_pitch" type="revolute">
    <origin xyz="0 0.030 0" rpy="0 0 0"/>
    <parent link="RR_hip"/>
    <child link="RR_thigh"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.5" upper="2.0" effort="2.5" velocity="8.0"/>
  </joint>
  <link name="RR_thigh">
    <visual>
      <origin xyz="0 0 -0.04"/>
      <geometry><mesh filename="package://minipup_description/meshes/thigh.dae"/></geometry>
    </visual>
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0.1 0"/>
      <mass value="0.12"/>
      <inertia ixx="8.5e-5" ixy="0" ixz="0" iyy="8.7e-5" iyz="0" izz="1.0e-5"/>
    </inertial>
  </link>
  <joint name="RR_knee" type="revolute">
    <origin xyz="0 0 -0.08"/>
    <parent link="RR_thigh"/>
    <child link="RR_calf"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.6" upper="-0.3" effort="2.5" velocity="8.0"/>
  </joint>
  <link name="RR_calf">
    <inertial>
      <origin xyz="0 0 -0.035"/>
      <mass value="0.06"/>
      <inertia ixx="4.2e-5" ixy="0" ixz="0" iyy="4.2e-5" iyz="0" izz="2.7e-6"/>
    </inertial>
  </link>
  <joint name="RR_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.08" rpy="0 0 0"/>
    <parent link="RR_calf"/>
    <child link="RR_foot"/>
  </joint>
  <link name="RR_foot">
    <collision><geometry><sphere radius="0.012"/></geometry></collision>
    <inertial>
      <mass value="0.01"/>
      <inertia ixx="5.76e-7" ixy="0" ixz="0" iyy="5.76e-7" iyz="0" izz="5.76e-7"/>
    </inertial>
  </link>
  <transmission name="RR_knee_tran">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="RR_knee"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="RR_knee_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>

  <gazebo reference="base_link"><material>Gazebo/Grey</material></gazebo>
</robot>
