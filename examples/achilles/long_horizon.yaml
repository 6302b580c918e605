# A longer MPC horizon at the same N (docs/walker.md#uneven-knots): an overlay of walker.yaml.
# 12 knots 0.02 s apart, then 13 knots 0.08 s apart: 1.28 s instead of 0.5 s. On the tuning
# draws it survives more of the terrain at 0.5 m/s (26, 23, 23 against 18, 20, 19 of 30) and
# loses standing pushes (31 and 29 against 37 of 40): docs/experiments.md#the-terrain-trade-off.
#   achilles_walk --scenario terrain --config examples/achilles/walker.yaml \
#     --config examples/achilles/long_horizon.yaml
mpc:
  fine_steps: 12
  coarse_stride: 4
