# NOT SimSpark: naowalk's earlier "ideal" agent timing, kept for comparison. An in-world servo
# reacts to the true joint angle in the same step, the accelerometer is fresh and joint rates
# are the true ones; no SimSpark agent can do this, so figures measured here do not transfer
# to the server. Everything else is configs/world.yaml. `naowalk walk --timing ideal` is the
# same as `--config configs/world_ideal.yaml`.
timing: ideal
