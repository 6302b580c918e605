<?xml version="1.0"?>
<!--
  Strider with two-axis ankles: examples/strider/strider.urdf with an ankle roll joint (axis x,
  +-0.6 rad, 40 N m) after each ankle pitch, at the same point; the foot (its inertia, frame and
  spheres) rides on the roll link, the pitch link keeps a 50 g bearing. Six joints per leg: no
  closed-form IK, so its description selects the numeric one (leg_ik: numeric).
  q = [quat w,x,y,z, p, left leg 6, right leg 6], nq = 19, nv = 18.
-->
<robot name="strider_roll">
  <material name="black">
    <color rgba="0.2 0.2 0.2 1" />
  </material>
  <link name="base_link" />
  <joint name="base_to_torso_joint" type="fixed">
    <parent link="base_link" />
    <child link="torso" />
  </joint>
  <link name="torso">
    <inertial>
      <origin xyz="0 0 -0.107903" />
      <mass value="12.0" />
      <inertia ixx="0.249652" iyy="0.148894" izz="0.127187" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="static_com_joint" type="fixed">
    <parent link="torso" />
    <child link="static_com" />
    <origin xyz="-0.001 0 -0.28" />
  </joint>
  <link name="static_com">
    <inertial>
      <mass value="0.001" />
      <inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="left_hip_yaw_joint" type="revolute">
    <parent link="torso" />
    <child link="left_hip_yaw" />
    <origin xyz="0 0.09 -0.334" />
    <axis xyz="0 0 1" />
    <limit lower="-1" upper="1" effort="40" velocity="20" />
    <dynamics damping="0.01" />
  </joint>
  <link name="left_hip_yaw">
    <inertial>
      <origin xyz="-0.066483 -0.001451 -0.062589" />
      <mass value="0.80187" />
      <inertia ixx="0.001907" iyy="0.002034" izz="0.001175" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="left_hip_roll_joint" type="revolute">
    <parent link="left_hip_yaw" />
    <child link="left_hip_roll" />
    <origin xyz="-0.055 0 -0.083" />
    <axis xyz="1 0 0" />
    <limit lower="-1" upper="1" effort="40" velocity="10" />
    <dynamics damping="0.01" />
  </joint>
  <link name="left_hip_roll">
    <inertial>
      <origin xyz="0.0465 0.055 0.000784" />
      <mass value="0.843" />
      <inertia ixx="0.000867" iyy="0.001086" izz="0.001082" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="left_hip_pitch_joint" type="revolute">
    <parent link="left_hip_roll" />
    <child link="left_hip_pitch" />
    <origin xyz="0.055 0.0395 0" />
    <axis xyz="0 1 0" />
    <limit lower="-1.5" upper="1.5" effort="40" velocity="20" />
    <dynamics damping="0.01" />
  </joint>
  <link name="left_hip_pitch">
    <inertial>
      <origin xyz="0.0139 -0.0336 -0.0898182" />
      <mass value="2.86" />
      <inertia ixx="0.0340032" iyy="0.028556" izz="0.00702" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="left_hip_center_joint" type="fixed">
    <parent link="left_hip_pitch" />
    <child link="left_hip_center" />
    <origin xyz="0 -0.0395 0" />
  </joint>
  <link name="left_hip_center">
    <inertial>
      <mass value="0.001" />
      <inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="left_knee_pitch_joint" type="revolute">
    <parent link="left_hip_pitch" />
    <child link="left_knee_pitch" />
    <origin xyz="0 -0.0395 -0.325" />
    <axis xyz="0 1 0" />
    <limit lower="0" upper="2" effort="40" velocity="10" />
    <dynamics damping="0.01" />
  </joint>
  <link name="left_knee_pitch">
    <inertial>
      <origin xyz="0.001 0.003 -0.154818" />
      <mass value="0.657091" />
      <inertia ixx="0.0109933" iyy="0.0109157" izz="0.000267091" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="left_ankle_pitch_joint" type="revolute">
    <parent link="left_knee_pitch" />
    <child link="left_ankle_pitch" />
    <origin xyz="0 0 -0.325" />
    <axis xyz="0 1 0" />
    <limit lower="-1" upper="1" effort="40" velocity="20" />
    <dynamics damping="0.01" />
  </joint>
  <link name="left_ankle_pitch">
    <inertial>
      <mass value="0.05" />
      <inertia ixx="1e-05" iyy="1e-05" izz="1e-05" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="left_ankle_roll_joint" type="revolute">
    <parent link="left_ankle_pitch" />
    <child link="left_ankle_roll" />
    <origin xyz="0 0 0" />
    <axis xyz="1 0 0" />
    <limit lower="-0.6" upper="0.6" effort="40" velocity="20" />
    <dynamics damping="0.01" />
  </joint>
  <link name="left_ankle_roll">
    <inertial>
      <origin xyz="0.0272 0 -0.0156" />
      <mass value="0.18" />
      <inertia ixx="3.1e-05" iyy="0.000286" izz="0.000272" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="left_foot_joint" type="fixed">
    <parent link="left_ankle_roll" />
    <child link="left_foot" />
  </joint>
  <link name="left_foot" />
  <joint name="left_foot_toe_joint" type="fixed">
    <parent link="left_ankle_roll" />
    <child link="left_foot_toe" />
    <origin xyz="0.09932 0 -0.01259" />
  </joint>
  <link name="left_foot_toe">
    <inertial>
      <mass value="0.001" />
      <inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0" />
    </inertial>
    <visual>
      <geometry>
        <sphere radius="0.039" />
      </geometry>
      <material name="black" />
    </visual>
    <collision>
      <geometry>
        <sphere radius="0.039" />
      </geometry>
    </collision>
  </link>
  <joint name="left_foot_heel_joint" type="fixed">
    <parent link="left_ankle_roll" />
    <child link="left_foot_heel" />
    <origin xyz="-0.01859 0 -0.01259" />
  </joint>
  <link name="left_foot_heel">
    <inertial>
      <mass value="0.001" />
      <inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0" />
    </inertial>
    <visual>
      <geometry>
        <sphere radius="0.039" />
      </geometry>
      <material name="black" />
    </visual>
    <collision>
      <geometry>
        <sphere radius="0.039" />
      </geometry>
    </collision>
  </link>
  <joint name="right_hip_yaw_joint" type="revolute">
    <parent link="torso" />
    <child link="right_hip_yaw" />
    <origin xyz="0 -0.09 -0.334" />
    <axis xyz="0 0 1" />
    <limit lower="-1" upper="1" effort="40" velocity="20" />
    <dynamics damping="0.01" />
  </joint>
  <link name="right_hip_yaw">
    <inertial>
      <origin xyz="-0.066483 0.001451 -0.062589" />
      <mass value="0.80187" />
      <inertia ixx="0.001907" iyy="0.002034" izz="0.001175" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="right_hip_roll_joint" type="revolute">
    <parent link="right_hip_yaw" />
    <child link="right_hip_roll" />
    <origin xyz="-0.055 0 -0.083" />
    <axis xyz="1 0 0" />
    <limit lower="-1" upper="1" effort="40" velocity="10" />
    <dynamics damping="0.01" />
  </joint>
  <link name="right_hip_roll">
    <inertial>
      <origin xyz="0.0465 -0.055 0.000784" />
      <mass value="0.843" />
      <inertia ixx="0.000867" iyy="0.001086" izz="0.001082" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="right_hip_pitch_joint" type="revolute">
    <parent link="right_hip_roll" />
    <child link="right_hip_pitch" />
    <origin xyz="0.055 -0.0395 0" />
    <axis xyz="0 1 0" />
    <limit lower="-1.5" upper="1.5" effort="40" velocity="20" />
    <dynamics damping="0.01" />
  </joint>
  <link name="right_hip_pitch">
    <inertial>
      <origin xyz="0.0139 0.0336 -0.0898182" />
      <mass value="2.86" />
      <inertia ixx="0.0340032" iyy="0.028556" izz="0.00702" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="right_hip_center_joint" type="fixed">
    <parent link="right_hip_pitch" />
    <child link="right_hip_center" />
    <origin xyz="0 0.0395 0" />
  </joint>
  <link name="right_hip_center">
    <inertial>
      <mass value="0.001" />
      <inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="right_knee_pitch_joint" type="revolute">
    <parent link="right_hip_pitch" />
    <child link="right_knee_pitch" />
    <origin xyz="0 0.0395 -0.325" />
    <axis xyz="0 1 0" />
    <limit lower="0" upper="2" effort="40" velocity="10" />
    <dynamics damping="0.01" />
  </joint>
  <link name="right_knee_pitch">
    <inertial>
      <origin xyz="0.001 -0.003 -0.154818" />
      <mass value="0.657091" />
      <inertia ixx="0.0109933" iyy="0.0109157" izz="0.000267091" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="right_ankle_pitch_joint" type="revolute">
    <parent link="right_knee_pitch" />
    <child link="right_ankle_pitch" />
    <origin xyz="0 0 -0.325" />
    <axis xyz="0 1 0" />
    <limit lower="-1" upper="1" effort="40" velocity="20" />
    <dynamics damping="0.01" />
  </joint>
  <link name="right_ankle_pitch">
    <inertial>
      <mass value="0.05" />
      <inertia ixx="1e-05" iyy="1e-05" izz="1e-05" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="right_ankle_roll_joint" type="revolute">
    <parent link="right_ankle_pitch" />
    <child link="right_ankle_roll" />
    <origin xyz="0 0 0" />
    <axis xyz="1 0 0" />
    <limit lower="-0.6" upper="0.6" effort="40" velocity="20" />
    <dynamics damping="0.01" />
  </joint>
  <link name="right_ankle_roll">
    <inertial>
      <origin xyz="0.0272 0 -0.0156" />
      <mass value="0.18" />
      <inertia ixx="3.1e-05" iyy="0.000286" izz="0.000272" ixy="0" ixz="0" iyz="0" />
    </inertial>
  </link>
  <joint name="right_foot_joint" type="fixed">
    <parent link="right_ankle_roll" />
    <child link="right_foot" />
  </joint>
  <link name="right_foot" />
  <joint name="right_foot_toe_joint" type="fixed">
    <parent link="right_ankle_roll" />
    <child link="right_foot_toe" />
    <origin xyz="0.09932 0 -0.01259" />
  </joint>
  <link name="right_foot_toe">
    <inertial>
      <mass value="0.001" />
      <inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0" />
    </inertial>
    <visual>
      <geometry>
        <sphere radius="0.039" />
      </geometry>
      <material name="black" />
    </visual>
    <collision>
      <geometry>
        <sphere radius="0.039" />
      </geometry>
    </collision>
  </link>
  <joint name="right_foot_heel_joint" type="fixed">
    <parent link="right_ankle_roll" />
    <child link="right_foot_heel" />
    <origin xyz="-0.01859 0 -0.01259" />
  </joint>
  <link name="right_foot_heel">
    <inertial>
      <mass value="0.001" />
      <inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0" />
    </inertial>
    <visual>
      <geometry>
        <sphere radius="0.039" />
      </geometry>
      <material name="black" />
    </visual>
    <collision>
      <geometry>
        <sphere radius="0.039" />
      </geometry>
    </collision>
  </link>
  <transmission name="left_hip_yaw_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_hip_yaw_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="left_hip_yaw_actuator">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="left_hip_roll_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_hip_roll_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="left_hip_roll_actuator">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="left_hip_pitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_hip_pitch_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="left_hip_pitch_actuator">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="left_knee_pitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_knee_pitch_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="left_knee_pitch_actuator">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="left_ankle_pitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_ankle_pitch_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="left_ankle_pitch_actuator">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="right_hip_yaw_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_hip_yaw_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="right_hip_yaw_actuator">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="right_hip_roll_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_hip_roll_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="right_hip_roll_actuator">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="right_hip_pitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_hip_pitch_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="right_hip_pitch_actuator">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="right_knee_pitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_knee_pitch_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="right_knee_pitch_actuator">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="right_ankle_pitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_ankle_pitch_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="right_ankle_pitch_actuator">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
</robot>
