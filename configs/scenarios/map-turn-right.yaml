# Omnidirectional speed map (README): turn right in place as fast as possible for 10 s. The turn
# per step comes from the walk parameters; drifting off the spot is penalised.
name: map-turn-right
description: fastest turn right in place
seconds: 10
params: walk_map_turn_right.yaml
start: {x_m: 0.0, y_m: 0.0, yaw_rad: 0.0}
objective: {turn: right}
commands:
  - {at_s: 0.0, walk: true, step_x_m: params, step_y_m: params, step_theta_rad: params}
