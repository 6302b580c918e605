<?xml version="1.0"?>
<!-- Acrobot in the x-z plane: two 1 m links about y, 1 kg at each far end; the shoulder is
     unactuated (problem.unactuated_dofs), the elbow actuated. -->
<robot name="acrobot">
  <link name="world"/>
  <joint name="shoulder" type="continuous">
    <parent link="world"/>
    <child link="upper"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="upper">
    <inertial>
      <origin xyz="0 0 -1"/>
      <mass value="1"/>
      <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="elbow" type="continuous">
    <parent link="upper"/>
    <child link="lower"/>
    <origin xyz="0 0 -1"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="lower">
    <inertial>
      <origin xyz="0 0 -1"/>
      <mass value="1"/>
      <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
</robot>
