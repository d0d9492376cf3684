# Omnidirectional speed map (README): turn left in place as fast as possible for 10 s. The turn
# per step comes from the walk parameters; drifting off the spot is penalised.
name: map-turn-left
description: fastest turn left in place
seconds: 10
params: walk_map_turn_left.yaml
start: {x_m: 0.0, y_m: 0.0, yaw_rad: 0.0}
objective: {turn: left}
commands:
  - {at_s: 0.0, walk: true, step_x_m: params, step_y_m: params, step_theta_rad: params}
