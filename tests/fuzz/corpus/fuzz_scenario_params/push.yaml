# Walk forward and take a sideways shove on the torso (0.3 N s impulse at t = 4 s); the run
# reports whether the robot recovered (did not fall).
name: push
description: walk forward, sideways push at 4 s
seconds: 10
params: walk_omni.yaml
start: {x_m: 0.0, y_m: 0.0, yaw_rad: 0.0}
commands:
  - {at_s: 0.0, walk: true, step_x_m: 0.03, step_y_m: 0.0, step_theta_rad: 0.0}
pushes:
  - {at_s: 4.0, force_n: [0.0, 3.0, 0.0], duration_s: 0.1}
