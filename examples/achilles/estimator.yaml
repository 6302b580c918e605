# The state estimator on (docs/walker.md#state-estimator). cimpc's defaults have it on since
# the changelog entry of 2026-12-23, so over walker.yaml this overlay changes nothing; it turns
# the estimator on over paper.yaml, and the commands of docs/experiments.md that name it still run:
#   cimpc-experiments --experiment uncertainty --noise-reach controller \
#     --config examples/achilles/walker.yaml --config examples/achilles/estimator.yaml
estimator:
  enabled: true
