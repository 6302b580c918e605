# Achilles standing on flat ground: hold the paper's standing configuration q0 for 1.25 s with
# the base wrench constrained to zero, so the ground (six contact spheres: toes, heels, hands)
# must carry the robot. Weights, q0 and contact parameters: the paper's MPC settings (its
# Table III, examples/achilles/paper.yaml, docs/method/idto.md#achilles-humanoid), written
# per velocity coordinate in v order: base rotation (3), base position (3), left leg (hip yaw,
# hip roll, hip pitch, knee, ankle), left arm (shoulder pitch, roll, yaw, elbow), right leg,
# right arm.
urdf: ../achilles/achilles.urdf
floating_base: true
environment:
  half_spaces:
    - {name: ground, normal: [0, 0, 1], offset: 0.0}
problem:
  N: 25
  dt: 0.05
  # (w, x, y, z), base position, left leg, left arm, right leg, right arm; normalized on read
  q_init: [1.0, -0.0, 0.0031, -0.0,  0.0, 0.0, 0.9501,
           0.0, -0.0002, -0.4752, 1.0012, -0.5245,  0.0001, 0.0, 0.0, 0.0,
           -0.0, 0.0002, -0.4752, 1.0012, -0.5245,  0.0001, 0.0, 0.0, 0.0]
  nominal:
    goal: [1.0, -0.0, 0.0031, -0.0,  0.0, 0.0, 0.9501,
           0.0, -0.0002, -0.4752, 1.0012, -0.5245,  0.0001, 0.0, 0.0, 0.0,
           -0.0, 0.0002, -0.4752, 1.0012, -0.5245,  0.0001, 0.0, 0.0, 0.0]
  Qq: [4.0, 4.0, 4.0,  1.0, 1.0, 1.0,
       0.4, 0.4, 0.4, 0.3, 0.8,  0.1, 0.1, 0.01, 0.01,
       0.4, 0.4, 0.4, 0.3, 0.8,  0.1, 0.1, 0.01, 0.01]
  Qv: [0.4, 0.4, 0.4,  0.1, 0.1, 0.1,
       0.03, 0.03, 0.03, 0.03, 0.08,  0.01, 0.01, 0.001, 0.003,
       0.03, 0.03, 0.03, 0.03, 0.08,  0.01, 0.01, 0.001, 0.003]
  R: [100.0, 100.0, 100.0,  100.0, 100.0, 100.0,
      0.001, 0.001, 0.001, 0.001, 0.0005,  0.005, 0.005, 0.005, 0.005,
      0.001, 0.001, 0.001, 0.001, 0.0005,  0.005, 0.005, 0.005, 0.005]
  # terminal weights: 10 x the running ones (Qf_q_scaling = Qf_v_scaling = 10)
  Qf_q: [40.0, 40.0, 40.0,  10.0, 10.0, 10.0,
         4.0, 4.0, 4.0, 3.0, 8.0,  1.0, 1.0, 0.1, 0.1,
         4.0, 4.0, 4.0, 3.0, 8.0,  1.0, 1.0, 0.1, 0.1]
  Qf_v: [4.0, 4.0, 4.0,  1.0, 1.0, 1.0,
         0.3, 0.3, 0.3, 0.3, 0.8,  0.1, 0.1, 0.01, 0.03,
         0.3, 0.3, 0.3, 0.3, 0.8,  0.1, 0.1, 0.01, 0.03]
  # omitted unactuated_dofs: the six base velocities of the free joint
solver:
  max_iterations: 15
  equality_constraints: true   # the paper runs MPC with false; on here to zero the base wrench
  scaling: true
  trust_region_initial: 0.1
  trust_region_max: 1.0e5
  contact:
    stiffness: 2000
    dissipation_velocity: 0.1
    smoothing: 0.008
    friction_coefficient: 0.5
    stiction_velocity: 0.5
initial_guess: initial
