# Planar hopper (after the IDTO hopper, docs/method/idto.md#hopper): move the body 0.5 m
# forward in 2 s; the foot has to leave the ground to get there. q = (x, z, hip, knee); x, z
# unactuated.
urdf: hopper.urdf
floating_base: false
environment:
  half_spaces:
    - {name: ground, normal: [0, 0, 1], offset: 0.0}
problem:
  N: 40
  dt: 0.05
  q_init: [0.0, 0.545, 0.5, -1.0]
  nominal:
    start: [0.0, 0.545, 0.5, -1.0]
    goal: [0.5, 0.545, 0.5, -1.0]
  Qq: 1.0
  Qv: 0.1
  R: [100.0, 100.0, 0.1, 0.1]
  Qf_q: [300.0, 10.0, 10.0, 10.0]   # x weighted up: the goal is worth a hop
  Qf_v: 1.0
  unactuated_dofs: [0, 1]
solver:
  max_iterations: 200
  equality_constraints: true
  trust_region_initial: 1.0e-3
  contact:
    stiffness: 800
    smoothing: 0.01
    dissipation_velocity: 0.1
    friction_coefficient: 1.0
    stiction_velocity: 0.05
initial_guess: goal
