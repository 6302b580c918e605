# The Achilles humanoid as a biped (docs/walker.md#robot-description): which joints are the
# legs and arms, which frame is each foot, and what each contact sphere is for. Every name is
# checked against the URDF when the walker loads it.
name: achilles
urdf: achilles.urdf
legs:   # hip yaw, hip roll, hip pitch, knee, ankle pitch
  left:
    joints: [left_hip_yaw_joint, left_hip_roll_joint, left_hip_pitch_joint, left_knee_pitch_joint,
             left_ankle_pitch_joint]
    foot: left_foot
  right:
    joints: [right_hip_yaw_joint, right_hip_roll_joint, right_hip_pitch_joint, right_knee_pitch_joint,
             right_ankle_pitch_joint]
    foot: right_foot
arms:   # shoulder pitch, shoulder roll, shoulder yaw, elbow pitch
  left: [left_shoulder_pitch_joint, left_shoulder_roll_joint, left_shoulder_yaw_joint, left_elbow_pitch_joint]
  right: [right_shoulder_pitch_joint, right_shoulder_roll_joint, right_shoulder_yaw_joint, right_elbow_pitch_joint]
contact_spheres:
  left_foot_toe: {side: left, role: toe}
  left_foot_heel: {side: left, role: heel}
  left_hand: {side: left, role: hand}
  right_foot_toe: {side: right, role: toe}
  right_foot_heel: {side: right, role: heel}
  right_hand: {side: right, role: hand}
# The standing configuration every walk starts from and the MPC's standing reference returns to
# (the paper's, rounded to 1e-4): base pitched 0.0062 rad at 0.9501 m, knees bent; joints not
# named are at 0.
standing:
  base_position: [0.0, 0.0, 0.9501]     # [m]
  base_quaternion: [1.0, 0.0, 0.0031, 0.0]  # w x y z, normalized on reading
  joints:                               # [rad]
    left_hip_roll_joint: -0.0002
    left_hip_pitch_joint: -0.4752
    left_knee_pitch_joint: 1.0012
    left_ankle_pitch_joint: -0.5245
    left_shoulder_pitch_joint: 0.0001
    right_hip_roll_joint: 0.0002
    right_hip_pitch_joint: -0.4752
    right_knee_pitch_joint: 1.0012
    right_ankle_pitch_joint: -0.5245
    right_shoulder_pitch_joint: 0.0001
# The HLIP's COM point: a marker fixed to the torso at (-0.001, 0, -0.28) m.
com_frame: static_com
