# Turn in place to the left for 10 s.
name: turn
description: turn in place, counter-clockwise
seconds: 10
params: walk_omni.yaml
start: {x_m: 0.0, y_m: 0.0, yaw_rad: 0.0}
commands:
  - {at_s: 0.0, walk: true, step_x_m: 0.0, step_y_m: 0.0, step_theta_rad: 0.15}
