# Strider with two-axis ankles (strider_roll.urdf): six joints per leg, the last an ankle roll.
# The closed-form leg IK does not apply; the reference generator solves each knot's leg angles
# numerically (damped Newton on the foot frame's pose, docs/walker.md#robot-description).
name: strider_roll
urdf: strider_roll.urdf
leg_ik: numeric
legs:   # hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll
  left:
    joints: [left_hip_yaw_joint, left_hip_roll_joint, left_hip_pitch_joint, left_knee_pitch_joint,
             left_ankle_pitch_joint, left_ankle_roll_joint]
    foot: left_foot
  right:
    joints: [right_hip_yaw_joint, right_hip_roll_joint, right_hip_pitch_joint, right_knee_pitch_joint,
             right_ankle_pitch_joint, right_ankle_roll_joint]
    foot: right_foot
contact_spheres:
  left_foot_toe: {side: left, role: toe}
  left_foot_heel: {side: left, role: heel}
  right_foot_toe: {side: right, role: toe}
  right_foot_heel: {side: right, role: heel}
# Strider's standing pose; the ankle rolls undo the hip rolls, so the feet are flat
standing:
  base_position: [0.0, 0.0, 1.0378]     # [m]
  base_quaternion: [1.0, 0.0, 0.0031, 0.0]  # w x y z, normalized on reading
  joints:                               # [rad]
    left_hip_roll_joint: -0.0002
    left_hip_pitch_joint: -0.4752
    left_knee_pitch_joint: 1.0012
    left_ankle_pitch_joint: -0.5245
    left_ankle_roll_joint: 0.0002
    right_hip_roll_joint: 0.0002
    right_hip_pitch_joint: -0.4752
    right_knee_pitch_joint: 1.0012
    right_ankle_pitch_joint: -0.5245
    right_ankle_roll_joint: -0.0002
