# The paper's values (its parameter file, commit 09dd4e3): an overlay of walker.yaml that undoes
# cimpc's changes (docs/walker.md#changelog), for reproducing the paper:
#   achilles_walk --config examples/achilles/walker.yaml --config examples/achilles/paper.yaml
#   cimpc-experiments --config examples/achilles/walker.yaml --config examples/achilles/paper.yaml
# A test checks that walker.yaml + this file equal WalkerParameters::paper_defaults().
mpc:
  time_step: 0.05           # [s] N = 25 knots: a 1.25 s horizon
  # per velocity coordinate: base rotation (3), base position (3), left leg (5), left arm (4),
  # right leg (5), right arm (4). The paper's 4.0 on the four quaternion entries acts on the
  # rotation vector as 4 / 4 = 1.0.
  Qq: [1.0, 1.0, 1.0,  1.0, 1.0, 1.0,
       0.4, 0.4, 0.4, 0.3, 0.8,  0.1, 0.1, 0.01, 0.01,
       0.4, 0.4, 0.4, 0.3, 0.8,  0.1, 0.1, 0.01, 0.01]
  Qv: [0.4, 0.4, 0.4,  0.1, 0.1, 0.1,
       0.03, 0.03, 0.03, 0.03, 0.08,  0.01, 0.01, 0.001, 0.003,
       0.03, 0.03, 0.03, 0.03, 0.08,  0.01, 0.01, 0.001, 0.003]
  R: [100, 100, 100,  100, 100, 100,
      0.001, 0.001, 0.001, 0.001, 0.0005,  0.005, 0.005, 0.005, 0.005,
      0.001, 0.001, 0.001, 0.001, 0.0005,  0.005, 0.005, 0.005, 0.005]
  solver:
    contact:
      smoothing: 0.008      # [m]
hlip:
  z_apex: 0.08              # [m] swing apex height
  blend_rho1: 5.0           # alpha(phi) = 0.5 tanh(rho1 (phi - rho2)) + 0.5
  blend_rho2: 0.5
