# QuickStep with substeps, noise and the ideal in-world servo: the non-default branches.
timing: ideal
physics: {step_s: 0.02, substeps: 2, stepper: quick_step, quickstep_iterations: 30}
servo: {kp_per_s: 30, kd: 0.1}
sensors:
  quantize_like_simspark: false
  noise: {joint_angle_rad: 0.01, gyro_radps: 0.02}
