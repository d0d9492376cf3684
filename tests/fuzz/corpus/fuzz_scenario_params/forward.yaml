# The paper's maximum-speed test: start 10 m before the midline, facing it, and walk forward
# as fast as possible for 10 s without deviating sideways or falling.
name: forward
description: walk straight ahead as fast as possible
seconds: 10
params: walk_forward.yaml
start: {x_m: -10.0, y_m: 0.0, yaw_rad: 0.0}
commands:
  - {at_s: 0.0, walk: true, step_x_m: params, step_y_m: params, step_theta_rad: params}
