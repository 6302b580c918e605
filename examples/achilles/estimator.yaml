# The state estimator on (docs/walker.md#state-estimator): an overlay of walker.yaml.
#   cimpc-experiments --experiment uncertainty --noise-reach controller \
#     --config examples/achilles/walker.yaml --config examples/achilles/estimator.yaml
estimator:
  enabled: true
