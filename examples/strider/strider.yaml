# Strider as a biped (docs/walker.md#robot-description): cimpc's second example robot, 18 %
# longer legs than Achilles, a heavier torso and no arms. Every name is checked against the URDF
# when a walker loads it; the leg geometry, the COM point and the settings' scale are measured
# from the model.
name: strider
urdf: strider.urdf
legs:   # hip yaw, hip roll, hip pitch, knee, ankle pitch
  left:
    joints: [left_hip_yaw_joint, left_hip_roll_joint, left_hip_pitch_joint, left_knee_pitch_joint,
             left_ankle_pitch_joint]
    foot: left_foot
  right:
    joints: [right_hip_yaw_joint, right_hip_roll_joint, right_hip_pitch_joint, right_knee_pitch_joint,
             right_ankle_pitch_joint]
    foot: right_foot
contact_spheres:
  left_foot_toe: {side: left, role: toe}
  left_foot_heel: {side: left, role: heel}
  right_foot_toe: {side: right, role: toe}
  right_foot_heel: {side: right, role: heel}
# Achilles' standing joint angles on the longer legs; the base at the height where the spheres
# touch the floor (1.0393 m) less Achilles' 1.5 mm of initial compression.
standing:
  base_position: [0.0, 0.0, 1.0378]     # [m]
  base_quaternion: [1.0, 0.0, 0.0031, 0.0]  # w x y z, normalized on reading
  joints:                               # [rad]
    left_hip_roll_joint: -0.0002
    left_hip_pitch_joint: -0.4752
    left_knee_pitch_joint: 1.0012
    left_ankle_pitch_joint: -0.5245
    right_hip_roll_joint: 0.0002
    right_hip_pitch_joint: -0.4752
    right_knee_pitch_joint: 1.0012
    right_ankle_pitch_joint: -0.5245
# no com_frame: the HLIP's COM point is the standing configuration's whole-body COM
