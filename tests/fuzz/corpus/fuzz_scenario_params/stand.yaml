# Stand still on the walk engine's idle posture.
name: stand
description: stand still in the walking posture
seconds: 10
params: walk_omni.yaml
start: {x_m: 0.0, y_m: 0.0, yaw_rad: 0.0}
commands:
  - {at_s: 0.0, walk: false}
