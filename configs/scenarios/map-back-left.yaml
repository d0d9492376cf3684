# Omnidirectional speed map (README): walk back-left (field direction 135 deg) as fast as possible for
# 10 s from the centre circle, holding the heading. The step comes from the walk parameters.
name: map-back-left
description: fastest walk back-left (135 deg)
seconds: 10
params: walk_map_back_left.yaml
start: {x_m: 0.0, y_m: 0.0, yaw_rad: 0.0}
objective: {direction_deg: 135}
commands:
  - {at_s: 0.0, walk: true, step_x_m: params, step_y_m: params, step_theta_rad: params}
