<?xml version="1.0"?>
<!-- Planar one-legged hopper on a boom: the body slides along world x and z (unactuated
     prismatic joints, no pitch), a two-segment leg with actuated hip and knee about y, and one
     foot sphere (r = 0.03 m) at the shin's end. Masses 1 / 0.2 / 0.1 kg as the IDTO hopper
     (docs/method/idto.md#hopper).
     q = (x, z, hip, knee); z is the hip height above the ground plane z = 0. -->
<robot name="hopper">
  <link name="world"/>
  <joint name="base_x" type="prismatic">
    <parent link="world"/>
    <child link="slider"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="slider"/>
  <joint name="base_z" type="prismatic">
    <parent link="slider"/>
    <child link="body"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="body">
    <inertial>
      <mass value="1"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="hip" type="revolute">
    <parent link="body"/>
    <child link="thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="50" velocity="20"/>
  </joint>
  <link name="thigh">
    <inertial>
      <origin xyz="0 0 -0.15"/>
      <mass value="0.2"/>
      <inertia ixx="0.0015" iyy="0.0015" izz="0.0001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="knee" type="revolute">
    <parent link="thigh"/>
    <child link="shin"/>
    <origin xyz="0 0 -0.3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="0" effort="50" velocity="20"/>
  </joint>
  <link name="shin">
    <inertial>
      <origin xyz="0 0 -0.15"/>
      <mass value="0.1"/>
      <inertia ixx="0.00075" iyy="0.00075" izz="0.00005" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="ankle" type="fixed">
    <parent link="shin"/>
    <child link="foot"/>
    <origin xyz="0 0 -0.3"/>
  </joint>
  <link name="foot">
    <collision>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
</robot>
