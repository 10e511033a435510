<robot name="wheel">
  <link name="base"><inertial><mass value="2"/><inertia ixx="5e-3" iyy="8e-3" izz="9e-3" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="foot"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.3"/><inertia ixx="1e-3" iyy="2e-3" izz="1.5e-3" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="spin" type="continuous"><parent link="base"/><child link="foot"/>
    <origin xyz="0 0 -0.1" rpy="0 0.2 0"/><axis xyz="0 1 0"/><limit effort="2" velocity="5"/></joint>
</robot>
