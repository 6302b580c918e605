<?xml version="1.0"?>
<!--
  Achilles, the 24-DoF humanoid of "Reduced-Order Model Guided Contact-Implicit Model Predictive
  Control for Humanoid Locomotion" (Esteban, Kurtz, Ghansah, Ames): cimpc's own description,
  written from the facts of the published Achilles description (its kinematics, inertias and
  limits). SI units.

  Layout: base_link (massless root, where the floating base goes) welded to torso; then the
  left leg, left arm, right leg and right arm, each as joint -> child link in kinematic order.
  The file order of the torso's four limb joints fixes the coordinate order (README section 4):
  q = [quat w,x,y,z, p, left leg 5, left arm 4, right leg 5, right arm 4], nq = 25, nv = 24.
  Every joint origin has zero roll-pitch-yaw, so only xyz offsets appear. Inertia tensors are
  about the COM in axes parallel to the link frame (no off-diagonal terms).
  Fixed joints add 1 g marker links (hip_center, foot_toe, foot_heel, shoulder_center, hand,
  static_com) and the massless foot frames; loaders merge them into their parent body.
  The six collision spheres (toe, heel, hand) sit at the origins of their marker links.
-->
<robot name="achilles">
  <material name="black"><color rgba="0.2 0.2 0.2 1"/></material>

  <!-- ===== torso ===== -->
  <link name="base_link"/>
  <joint name="base_to_torso_joint" type="fixed">
    <parent link="base_link"/>
    <child link="torso"/>
  </joint>
  <link name="torso">
    <inertial>
      <origin xyz="0 0 -0.107903"/>
      <mass value="8.3"/>
      <inertia ixx="0.172676" iyy="0.102985" izz="0.087971" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <!-- HLIP target point: (-0.001, 0, -0.28) in the torso frame -->
  <joint name="static_com_joint" type="fixed">
    <parent link="torso"/>
    <child link="static_com"/>
    <origin xyz="-0.001 0 -0.28"/>
  </joint>
  <link name="static_com">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <!-- ===== left leg: spherical hip (yaw, roll, pitch), knee, ankle; damping 0.01 ===== -->
  <joint name="left_hip_yaw_joint" type="revolute">
    <parent link="torso"/>
    <child link="left_hip_yaw"/>
    <origin xyz="0 0.09 -0.334"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="35" velocity="20"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="left_hip_yaw">
    <inertial>
      <origin xyz="-0.066483 -0.001451 -0.062589"/>
      <mass value="0.80187"/>
      <inertia ixx="0.001907" iyy="0.002034" izz="0.001175" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="left_hip_roll_joint" type="revolute">
    <parent link="left_hip_yaw"/>
    <child link="left_hip_roll"/>
    <origin xyz="-0.055 0 -0.083"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="35" velocity="10"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="left_hip_roll">
    <inertial>
      <origin xyz="0.0465 0.055 0.000784"/>
      <mass value="0.843"/>
      <inertia ixx="0.000867" iyy="0.001086" izz="0.001082" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="left_hip_pitch_joint" type="revolute">
    <parent link="left_hip_roll"/>
    <child link="left_hip_pitch"/>
    <origin xyz="0.055 0.0395 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="35" velocity="20"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="left_hip_pitch">
    <inertial>
      <origin xyz="0.0139 -0.0336 -0.076"/>
      <mass value="2.42"/>
      <inertia ixx="0.0206" iyy="0.0173" izz="0.00594" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <!-- hip centre: where the three hip axes meet, (0, 0.09, -0.417) in the torso frame -->
  <joint name="left_hip_center_joint" type="fixed">
    <parent link="left_hip_pitch"/>
    <child link="left_hip_center"/>
    <origin xyz="0 -0.0395 0"/>
  </joint>
  <link name="left_hip_center">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="left_knee_pitch_joint" type="revolute">
    <parent link="left_hip_pitch"/>
    <child link="left_knee_pitch"/>
    <origin xyz="0 -0.0395 -0.275"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2" effort="35" velocity="10"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="left_knee_pitch">
    <inertial>
      <origin xyz="0.001 0.003 -0.131"/>
      <mass value="0.556"/>
      <inertia ixx="0.00666" iyy="0.006613" izz="0.000226" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="left_ankle_pitch_joint" type="revolute">
    <parent link="left_knee_pitch"/>
    <child link="left_ankle_pitch"/>
    <origin xyz="0 0 -0.275"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="35" velocity="20"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="left_ankle_pitch">
    <inertial>
      <origin xyz="0.0272 0 -0.0156"/>
      <mass value="0.18"/>
      <inertia ixx="3.1e-05" iyy="0.000286" izz="0.000272" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <!-- foot frame = ankle-pitch frame; toe and heel spheres 0.11791 m apart -->
  <joint name="left_foot_joint" type="fixed">
    <parent link="left_ankle_pitch"/>
    <child link="left_foot"/>
  </joint>
  <link name="left_foot"/>
  <joint name="left_foot_toe_joint" type="fixed">
    <parent link="left_ankle_pitch"/>
    <child link="left_foot_toe"/>
    <origin xyz="0.09932 0 -0.01259"/>
  </joint>
  <link name="left_foot_toe">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><sphere radius="0.039"/></geometry><material name="black"/></visual>
    <collision><geometry><sphere radius="0.039"/></geometry></collision>
  </link>
  <joint name="left_foot_heel_joint" type="fixed">
    <parent link="left_ankle_pitch"/>
    <child link="left_foot_heel"/>
    <origin xyz="-0.01859 0 -0.01259"/>
  </joint>
  <link name="left_foot_heel">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><sphere radius="0.039"/></geometry><material name="black"/></visual>
    <collision><geometry><sphere radius="0.039"/></geometry></collision>
  </link>

  <!-- ===== left arm: shoulder pitch, roll, yaw (no damping), elbow ===== -->
  <joint name="left_shoulder_pitch_joint" type="revolute">
    <parent link="torso"/>
    <child link="left_shoulder_pitch"/>
    <origin xyz="0 0.159 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.58" upper="1.58" effort="35" velocity="20"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="left_shoulder_pitch">
    <inertial>
      <origin xyz="0 0.05 0"/>
      <mass value="0.796"/>
      <inertia ixx="0.000943" iyy="0.00056" izz="0.000675" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="left_shoulder_roll_joint" type="revolute">
    <parent link="left_shoulder_pitch"/>
    <child link="left_shoulder_roll"/>
    <origin xyz="0 0.063 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="3.141592653589793" effort="9" velocity="20"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="left_shoulder_roll">
    <inertial>
      <origin xyz="0 0 -0.0708"/>
      <mass value="0.484"/>
      <inertia ixx="0.000498" iyy="0.000458" izz="0.000384" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="left_shoulder_center_joint" type="fixed">
    <parent link="left_shoulder_roll"/>
    <child link="left_shoulder_center"/>
  </joint>
  <link name="left_shoulder_center">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="left_shoulder_yaw_joint" type="revolute">
    <parent link="left_shoulder_roll"/>
    <child link="left_shoulder_yaw"/>
    <origin xyz="0 0 -0.0986"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.58" upper="1.58" effort="9" velocity="20"/>
  </joint>
  <link name="left_shoulder_yaw">
    <inertial>
      <origin xyz="0 0 -0.059"/>
      <mass value="0.5847"/>
      <inertia ixx="0.0007" iyy="0.000796" izz="0.000348" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="left_elbow_pitch_joint" type="revolute">
    <parent link="left_shoulder_yaw"/>
    <child link="left_elbow_pitch"/>
    <origin xyz="0 0 -0.133"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.58" upper="0" effort="9" velocity="10"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="left_elbow_pitch">
    <inertial>
      <origin xyz="0 0 -0.1284"/>
      <mass value="0.297"/>
      <inertia ixx="0.0018" iyy="0.0018" izz="0.0001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="left_hand_joint" type="fixed">
    <parent link="left_elbow_pitch"/>
    <child link="left_hand"/>
    <origin xyz="0 0 -0.192"/>
  </joint>
  <link name="left_hand">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><sphere radius="0.031"/></geometry><material name="black"/></visual>
    <collision><geometry><sphere radius="0.031"/></geometry></collision>
  </link>

  <!-- ===== right leg: spherical hip (yaw, roll, pitch), knee, ankle; damping 0.01 ===== -->
  <joint name="right_hip_yaw_joint" type="revolute">
    <parent link="torso"/>
    <child link="right_hip_yaw"/>
    <origin xyz="0 -0.09 -0.334"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="35" velocity="20"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="right_hip_yaw">
    <inertial>
      <origin xyz="-0.066483 0.001451 -0.062589"/>
      <mass value="0.80187"/>
      <inertia ixx="0.001907" iyy="0.002034" izz="0.001175" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="right_hip_roll_joint" type="revolute">
    <parent link="right_hip_yaw"/>
    <child link="right_hip_roll"/>
    <origin xyz="-0.055 0 -0.083"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="35" velocity="10"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="right_hip_roll">
    <inertial>
      <origin xyz="0.0465 -0.055 0.000784"/>
      <mass value="0.843"/>
      <inertia ixx="0.000867" iyy="0.001086" izz="0.001082" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="right_hip_pitch_joint" type="revolute">
    <parent link="right_hip_roll"/>
    <child link="right_hip_pitch"/>
    <origin xyz="0.055 -0.0395 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="35" velocity="20"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="right_hip_pitch">
    <inertial>
      <origin xyz="0.0139 0.0336 -0.076"/>
      <mass value="2.42"/>
      <inertia ixx="0.0206" iyy="0.0173" izz="0.00594" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <!-- hip centre: where the three hip axes meet, (0, -0.09, -0.417) in the torso frame -->
  <joint name="right_hip_center_joint" type="fixed">
    <parent link="right_hip_pitch"/>
    <child link="right_hip_center"/>
    <origin xyz="0 0.0395 0"/>
  </joint>
  <link name="right_hip_center">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="right_knee_pitch_joint" type="revolute">
    <parent link="right_hip_pitch"/>
    <child link="right_knee_pitch"/>
    <origin xyz="0 0.0395 -0.275"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2" effort="35" velocity="10"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="right_knee_pitch">
    <inertial>
      <origin xyz="0.001 -0.003 -0.131"/>
      <mass value="0.556"/>
      <inertia ixx="0.00666" iyy="0.006613" izz="0.000226" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="right_ankle_pitch_joint" type="revolute">
    <parent link="right_knee_pitch"/>
    <child link="right_ankle_pitch"/>
    <origin xyz="0 0 -0.275"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="35" velocity="20"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="right_ankle_pitch">
    <inertial>
      <origin xyz="0.0272 0 -0.0156"/>
      <mass value="0.18"/>
      <inertia ixx="3.1e-05" iyy="0.000286" izz="0.000272" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <!-- foot frame = ankle-pitch frame; toe and heel spheres 0.11791 m apart -->
  <joint name="right_foot_joint" type="fixed">
    <parent link="right_ankle_pitch"/>
    <child link="right_foot"/>
  </joint>
  <link name="right_foot"/>
  <joint name="right_foot_toe_joint" type="fixed">
    <parent link="right_ankle_pitch"/>
    <child link="right_foot_toe"/>
    <origin xyz="0.09932 0 -0.01259"/>
  </joint>
  <link name="right_foot_toe">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><sphere radius="0.039"/></geometry><material name="black"/></visual>
    <collision><geometry><sphere radius="0.039"/></geometry></collision>
  </link>
  <joint name="right_foot_heel_joint" type="fixed">
    <parent link="right_ankle_pitch"/>
    <child link="right_foot_heel"/>
    <origin xyz="-0.01859 0 -0.01259"/>
  </joint>
  <link name="right_foot_heel">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><sphere radius="0.039"/></geometry><material name="black"/></visual>
    <collision><geometry><sphere radius="0.039"/></geometry></collision>
  </link>

  <!-- ===== right arm: shoulder pitch, roll, yaw (no damping), elbow ===== -->
  <joint name="right_shoulder_pitch_joint" type="revolute">
    <parent link="torso"/>
    <child link="right_shoulder_pitch"/>
    <origin xyz="0 -0.159 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.58" upper="1.58" effort="35" velocity="20"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="right_shoulder_pitch">
    <inertial>
      <origin xyz="0 -0.05 0"/>
      <mass value="0.796"/>
      <inertia ixx="0.000943" iyy="0.00056" izz="0.000675" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="right_shoulder_roll_joint" type="revolute">
    <parent link="right_shoulder_pitch"/>
    <child link="right_shoulder_roll"/>
    <origin xyz="0 -0.063 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14" upper="0" effort="9" velocity="20"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="right_shoulder_roll">
    <inertial>
      <origin xyz="0 0 -0.0708"/>
      <mass value="0.484"/>
      <inertia ixx="0.000498" iyy="0.000458" izz="0.000384" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="right_shoulder_center_joint" type="fixed">
    <parent link="right_shoulder_roll"/>
    <child link="right_shoulder_center"/>
  </joint>
  <link name="right_shoulder_center">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="right_shoulder_yaw_joint" type="revolute">
    <parent link="right_shoulder_roll"/>
    <child link="right_shoulder_yaw"/>
    <origin xyz="0 0 -0.0986"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.58" upper="1.58" effort="9" velocity="20"/>
  </joint>
  <link name="right_shoulder_yaw">
    <inertial>
      <origin xyz="0 0 -0.059"/>
      <mass value="0.5847"/>
      <inertia ixx="0.0007" iyy="0.000796" izz="0.000348" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="right_elbow_pitch_joint" type="revolute">
    <parent link="right_shoulder_yaw"/>
    <child link="right_elbow_pitch"/>
    <origin xyz="0 0 -0.133"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.58" upper="0" effort="9" velocity="20"/>
    <dynamics damping="0.01"/>
  </joint>
  <link name="right_elbow_pitch">
    <inertial>
      <origin xyz="0 0 -0.1284"/>
      <mass value="0.297"/>
      <inertia ixx="0.0018" iyy="0.0018" izz="0.0001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="right_hand_joint" type="fixed">
    <parent link="right_elbow_pitch"/>
    <child link="right_hand"/>
    <origin xyz="0 0 -0.192"/>
  </joint>
  <link name="right_hand">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-06" iyy="1e-06" izz="1e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><sphere radius="0.031"/></geometry><material name="black"/></visual>
    <collision><geometry><sphere radius="0.031"/></geometry></collision>
  </link>

  <!-- ===== actuators: one per joint, direct drive, same order as the joints ===== -->
  <transmission name="left_hip_yaw_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_hip_yaw_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="left_hip_yaw_actuator"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="left_hip_roll_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_hip_roll_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="left_hip_roll_actuator"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="left_hip_pitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_hip_pitch_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="left_hip_pitch_actuator"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="left_knee_pitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_knee_pitch_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="left_knee_pitch_actuator"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="left_ankle_pitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_ankle_pitch_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="left_ankle_pitch_actuator"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="left_shoulder_pitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_shoulder_pitch_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="left_shoulder_pitch_actuator"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="left_shoulder_roll_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_shoulder_roll_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="left_shoulder_roll_actuator"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="left_shoulder_yaw_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_shoulder_yaw_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="left_shoulder_yaw_actuator"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="left_elbow_pitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_elbow_pitch_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="left_elbow_pitch_actuator"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="right_hip_yaw_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_hip_yaw_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="right_hip_yaw_actuator"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="right_hip_roll_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_hip_roll_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="right_hip_roll_actuator"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="right_hip_pitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_hip_pitch_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="right_hip_pitch_actuator"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="right_knee_pitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_knee_pitch_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="right_knee_pitch_actuator"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="right_ankle_pitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_ankle_pitch_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="right_ankle_pitch_actuator"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="right_shoulder_pitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_shoulder_pitch_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="right_shoulder_pitch_actuator"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="right_shoulder_roll_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_shoulder_roll_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="right_shoulder_roll_actuator"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="right_shoulder_yaw_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_shoulder_yaw_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="right_shoulder_yaw_actuator"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="right_elbow_pitch_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_elbow_pitch_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="right_elbow_pitch_actuator"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
</robot>
