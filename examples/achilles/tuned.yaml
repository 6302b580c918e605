# Overlay of walker.yaml with cimpc's one measured change to the paper's MPC weights:
#   achilles_walk --config examples/achilles/walker.yaml --config examples/achilles/tuned.yaml
# Q_v on the base's horizontal velocity 1.0 instead of 0.1. The base velocity reference is the
# command, so this makes the MPC resist a push instead of letting it speed the robot up, and
# velocity tracking improves (walk: mean |v_x error| 0.024 m/s against 0.047). It is not a push
# fix: the (50, -50, 0) N push for 0.2 s is survived at 8 of seeds 0-13 (17 of 0-33) against 7
# (18) with the paper's 0.1 at commit e362764; an older binary gave 14 of 14, the outcome is
# that sensitive. Measurements and commands: docs/walker.md.
mpc:
  Qv: [0.4, 0.4, 0.4,  1.0, 1.0, 0.1,
       0.03, 0.03, 0.03, 0.03, 0.08,  0.01, 0.01, 0.001, 0.003,
       0.03, 0.03, 0.03, 0.03, 0.08,  0.01, 0.01, 0.001, 0.003]
