# Omnidirectional speed map (README): walk forward-left (field direction 45 deg) as fast as possible for
# 10 s from the centre circle, holding the heading. The step comes from the walk parameters.
name: map-forward-left
description: fastest walk forward-left (45 deg)
seconds: 10
params: walk_map_forward_left.yaml
start: {x_m: 0.0, y_m: 0.0, yaw_rad: 0.0}
objective: {direction_deg: 45}
commands:
  - {at_s: 0.0, walk: true, step_x_m: params, step_y_m: params, step_theta_rad: params}
