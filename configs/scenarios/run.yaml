# The running test: from the stand pose 10 m before the midline, facing it, go as far forward as
# possible in 10 s without falling. A run policy (naowalk walk --scenario run --policy
# configs/policies/run_type0.yaml) plays it from the stand of these walk parameters; without a
# policy the paper's engine walks it with them, the baseline.
name: run
description: run straight ahead as far as possible in 10 s (a run policy; else the GA walk)
seconds: 10
params: walk_forward_ga.yaml
start: {x_m: -10.0, y_m: 0.0, yaw_rad: 0.0}
commands:
  - {at_s: 0.0, walk: true, step_x_m: params, step_y_m: params, step_theta_rad: params}
