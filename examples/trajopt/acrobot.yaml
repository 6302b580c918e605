# Acrobot swing-up (docs/method/idto.md#acrobot): unactuated shoulder (tau = 0 enforced), actuated
# elbow; from hanging (0, 0) to upright (3.1415, 0) in 2 s.
urdf: acrobot.urdf
floating_base: false
problem:
  N: 40
  dt: 0.05
  q_init: [0.0, 0.0]
  nominal:
    q_nom: [3.1415, 0.0]
  Qq: [1.0, 1.0]
  Qv: [1.0, 1.0]
  R: [1000.0, 0.1]
  Qf_q: [100.0, 100.0]
  Qf_v: [1.0, 1.0]
  unactuated_dofs: [0]
solver:
  max_iterations: 200   # IDTO example: 100; the constraint violation is 0.25 N m there, 1e-12 here
  scaling: false
  equality_constraints: true
  trust_region_initial: 1000.0
initial_guess: initial
