<?xml version="1.0"?>
<!-- Pendulum for the IDTO example's swing-up (docs/method/idto.md#pendulum): a 0.25 kg bob
     0.5 m below a pivot about y, damping 0.1 N m s (as tests/idto/solver_test.cpp: with 1 kg
     and R = 5 the optimum stays near horizontal, see docs/idto.md). -->
<robot name="pendulum">
  <link name="world"/>
  <joint name="pivot" type="continuous">
    <parent link="world"/>
    <child link="bob"/>
    <axis xyz="0 1 0"/>
    <dynamics damping="0.1"/>
  </joint>
  <link name="bob">
    <inertial>
      <origin xyz="0 0 -0.5"/>
      <mass value="0.25"/>
      <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
</robot>
