# The push-recovery test (naowalk push adds the push, tools/loop/push_recovery.h): walk forward
# at about 0.5 m/s with the hand-tuned set (step 0.085 m: 0.50 m/s without noise), take an
# impulse on the torso at 4 s over 0.1 s, and stay up for the 3 s after it.
name: push-recovery
description: walk forward at 0.5 m/s; the push-recovery tool pushes at 4 s
seconds: 7.1
params: walk_forward.yaml
start: {x_m: -10.0, y_m: 0.0, yaw_rad: 0.0}
commands:
  - {at_s: 0.0, walk: true, step_x_m: 0.085, step_y_m: 0.0, step_theta_rad: 0.0}
