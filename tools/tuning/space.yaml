# Search space of tools/tuning/tune.py for the walker's defaults (docs/experiments.md#tuning).
# Per candidate: the proposed controller on --seed-set tuning draws. Score: the sum of the
# suite's mean success rates (pushes standing and walking, terrain, wall, the uncertainty
# table), minus 1 for each violated target of docs/walker.md. About 190 trials, 3 min per
# candidate with two jobs.
suite:
  - {experiment: random_push, trials: 30, weight: 1.0}     # R = 175 N and 200 N, standing
  - {experiment: push_schedule, trials: 30, weight: 1.0}   # (50, -50, 0) N for 0.2 s, walking
  - {experiment: scenarios, trials: 10, weight: 1.0}       # terrain, wall, heights, turn, backward
  # the paper's table, terrain at 0.5 m/s included: left out of the first study, it is where
  # the defaults chosen without it regressed (docs/experiments.md#results-defaults)
  - {experiment: uncertainty, trials: 10, weight: 1.0}
constraints:
  - {experiment: velocity_tracking, row: profile, metric: mean_abs_vx_error_hold, max: 0.05}
  - {experiment: velocity_tracking, row: profile, metric: residual_speed_last_2s, max: 0.02}
  - {experiment: scenarios, row: backward, metric: toe_first_fraction, min: 0.8}
  - {experiment: scenarios, row: backward, metric: distance, min: 1.0}
  - {experiment: scenarios, row: turn, metric: final_heading_error_deg, max: 5.0}
  - {experiment: scenarios, row: heights, metric: rate, min: 1.0}
  - {experiment: scenarios, row: wall, metric: hand_contact, min: 0.8}
parameters:
  # the MPC's horizon: N = 25 knots of dt (0.5 s to 1.25 s)
  - {name: mpc_dt, key: mpc.time_step, low: 0.02, high: 0.05}
  # base orientation weights (rotation vector) and base angular-velocity weights
  - {name: base_rotation_q, key: mpc.Qq.base_rotation, low: 0.5, high: 5.0, log: true}
  - {name: base_omega_v, key: mpc.Qv.base_rotation, low: 0.1, high: 2.0, log: true}
  # base horizontal velocity: resisting a push rather than speeding up with it
  - {name: base_velocity_v, key: mpc.Qv.base_position, indices: [0, 1], low: 0.05, high: 2.0, log: true}
  - {name: hip_yaw_q, key: mpc.Qq.legs.hip_yaw, low: 0.1, high: 0.8, log: true}
  - {name: ankle_q, key: mpc.Qq.legs.ankle_pitch, low: 0.1, high: 1.0, log: true}
  - {name: ankle_v, key: mpc.Qv.legs.ankle_pitch, low: 0.02, high: 0.2, log: true}
  - {name: ankle_r, key: mpc.R.legs.ankle_pitch, low: 0.0002, high: 0.02, log: true}
  # the MPC's contact model
  - {name: contact_smoothing, key: mpc.solver.contact.smoothing, low: 0.004, high: 0.01}
  - {name: contact_stiffness, key: mpc.solver.contact.stiffness, low: 1500, high: 4000, log: true}
  - {name: contact_friction, key: mpc.solver.contact.friction_coefficient, low: 0.4, high: 0.7}
  - {name: swing_apex, key: hlip.z_apex, low: 0.05, high: 0.1}
  # the blend alpha = 1/2 tanh(rho1 (phi - rho2)) + 1/2 (backward walking needs a small rho2)
  - {name: blend_rho1, key: hlip.blend_rho1, low: 3.0, high: 15.0}
  - {name: blend_rho2, key: hlip.blend_rho2, low: 0.15, high: 0.6}
