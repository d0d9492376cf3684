# QuickStep with substeps, noise and velocity servos: the non-default branches.
physics: {step_s: 0.01, substeps: 2, stepper: quick_step, quickstep_iterations: 30}
servo: {mode: velocity}
sensors:
  quantize_like_simspark: false
  noise: {joint_angle_rad: 0.01, gyro_radps: 0.02}
