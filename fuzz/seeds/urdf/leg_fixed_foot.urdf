<?xml version="1.0"?>
<!-- A base, a revolute hip, a prismatic shin and a foot fixed to it with a collision sphere. -->
<robot name="leg">
  <link name="base">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-3" iyy="2e-3" izz="1.5e-3" ixy="1e-5" ixz="-2e-5" iyz="3e-5"/></inertial>
    <visual><geometry><box size="0.2 0.1 0.05"/></geometry></visual>
  </link>
  <link name="thigh">
    <inertial><origin xyz="0 0 -0.05" rpy="0 0 0"/><mass value="0.2"/>
      <inertia ixx="1e-3" iyy="2e-3" izz="1.5e-3" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="shin">
    <inertial><origin xyz="0 0 -0.05" rpy="0.1 0 0"/><mass value="0.1"/>
      <inertia ixx="1e-4" iyy="2e-4" izz="1.5e-4" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="foot">
    <collision><origin xyz="0 0 -0.01" rpy="0 0 0"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <joint name="hip" type="revolute">
    <parent link="base"/><child link="thigh"/>
    <origin xyz="0.05 0 -0.03" rpy="0 0 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="2" velocity="5"/>
  </joint>
  <joint name="knee" type="prismatic">
    <parent link="thigh"/><child link="shin"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="0.05" effort="20" velocity="1"/>
  </joint>
  <joint name="sole" type="fixed">
    <parent link="shin"/><child link="foot"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
  </joint>
</robot>
