# Pendulum swing-up (docs/method/idto.md#pendulum): hanging (q = 0) to upright (3.1415) in 2 s.
urdf: pendulum.urdf
floating_base: false
problem:
  N: 40
  dt: 0.05
  q_init: [0.0]
  v_init: [0.0]
  nominal:
    q_nom: [3.1415]   # one list: the same target at every knot
    v_nom: [0.0]
  Qq: 0.0
  Qv: 0.1
  R: 5.0
  Qf_q: 10.0
  Qf_v: 0.1
solver:
  max_iterations: 50
  trust_region_initial: 0.1
  trust_region_max: 1.0e5
  scaling: true
  scaling_method: double_sqrt
initial_guess: initial
