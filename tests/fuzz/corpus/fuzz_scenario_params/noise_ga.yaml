# Noise of the GA's evaluations (naowalk optimize default; the paper evaluates every candidate
# 3 times under different noise). Small sensor noise, and SimSpark's beam noise (±0.05 m,
# ±10 deg uniform) on the start pose. Same schema as `naowalk walk --noise`.
sensors:
  joint_angle_rad: 0.002     # rad, std
  joint_rate_radps: 0.0      # rad/s, std
  gyro_radps: 0.01           # rad/s, std
  accel_mps2: 0.05           # m/s^2, std
  foot_force_n: 0.5          # N, std
beam:
  xy_m: 0.05                 # m, uniform half-width
  yaw_rad: 0.1745            # rad (10 deg), uniform half-width
