# Walk, stop with both feet down, stand, walk again.
name: stop-and-go
description: walk 4 s, stop, stand 3 s, walk 4 s
seconds: 12
params: walk_omni.yaml
start: {x_m: 0.0, y_m: 0.0, yaw_rad: 0.0}
commands:
  - {at_s: 0.0, walk: true, step_x_m: 0.03, step_y_m: 0.0, step_theta_rad: 0.0}
  - {at_s: 4.0, walk: false}
  - {at_s: 7.5, walk: true, step_x_m: 0.03, step_y_m: 0.0, step_theta_rad: 0.0}
