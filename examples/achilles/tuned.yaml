# Overlay of walker.yaml with cimpc's measured changes to the paper's MPC (three numbers):
#   achilles_walk --config examples/achilles/walker.yaml --config examples/achilles/tuned.yaml
# - Q_v on the base's horizontal velocity 1.0 instead of 0.1: the base velocity reference is
#   the command, so the MPC resists a push instead of letting it speed the robot up;
# - the MPC's contact model stiffer and with more friction (k 3500 N/m instead of 2000,
#   mu 0.65 instead of 0.5; the simulator's world has mu 0.82): the MPC then plans the large
#   tangential foot forces a recovery step needs.
# Neither change alone helps much; together they recover the (50, -50, 0) N, 0.2 s push in
# 28 of 35 gait phases and at 76 of seeds 0-99 (the paper's values: 12 of 35 and 42 of 100),
# seed 0 included, and every other scenario still meets its target. The price: slower walking
# (walk: mean |v_x error| 0.080 m/s against 0.047). Neighbours (mu 0.6-0.7, k 3000-4000) give
# 27-30 of 35; k 10000 with mu 0.8 falls while standing. Measurements: docs/walker.md.
mpc:
  Qv: [0.4, 0.4, 0.4,  1.0, 1.0, 0.1,
       0.03, 0.03, 0.03, 0.03, 0.08,  0.01, 0.01, 0.001, 0.003,
       0.03, 0.03, 0.03, 0.03, 0.08,  0.01, 0.01, 0.001, 0.003]
  solver:
    contact:
      stiffness: 3500
      friction_coefficient: 0.65
