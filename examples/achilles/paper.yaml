# The paper's values (its parameter file, commit 09dd4e3): an overlay of walker.yaml that undoes
# cimpc's changes (docs/walker.md#changelog), for reproducing the paper:
#   achilles_walk --config examples/achilles/walker.yaml --config examples/achilles/paper.yaml
#   cimpc-experiments --config examples/achilles/walker.yaml --config examples/achilles/paper.yaml
# A test checks that walker.yaml + this file equal WalkerParameters::paper_defaults().
mpc:
  time_step: 0.05           # [s] N = 25 knots: a 1.25 s horizon
  # the paper's 4.0 on the four quaternion entries acts on the rotation vector as 4 / 4 = 1.0
  Qq:
    base_rotation: 1.0
    base_position: 1.0
    legs: {hip_yaw: 0.4, hip_roll: 0.4, hip_pitch: 0.4, knee: 0.3, ankle_pitch: 0.8}
    arms: [0.1, 0.1, 0.01, 0.01]
  Qv:
    base_rotation: 0.4
    base_position: 0.1
    legs: {hip_yaw: 0.03, hip_roll: 0.03, hip_pitch: 0.03, knee: 0.03, ankle_pitch: 0.08}
    arms: [0.01, 0.01, 0.001, 0.003]
  R:
    base_rotation: 100
    base_position: 100
    legs: {hip_yaw: 0.001, hip_roll: 0.001, hip_pitch: 0.001, knee: 0.001, ankle_pitch: 0.0005}
    arms: 0.005
  solver:
    contact:
      smoothing: 0.008      # [m]
hlip:
  z_apex: 0.08              # [m] swing apex height
  blend_rho1: 5.0           # alpha(phi) = 0.5 tanh(rho1 (phi - rho2)) + 0.5
  blend_rho2: 0.5
estimator:
  enabled: false            # the paper's controllers read the measured state
