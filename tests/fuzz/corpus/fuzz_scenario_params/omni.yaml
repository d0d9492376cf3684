# The paper's omnidirectional test: from standing, speed up smoothly to the target, then walk
# diagonally (forward and to the left at once) while turning right, for 20 s.
name: omni
description: diagonal walk (forward + left) while turning right
seconds: 20
params: walk_omni.yaml
start: {x_m: -5.0, y_m: 0.0, yaw_rad: 0.0}
commands:
  - {at_s: 0.0, walk: true, step_x_m: 0.03, step_y_m: 0.015, step_theta_rad: -0.06}
