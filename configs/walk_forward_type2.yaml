# Robot type 2's (fast ankle pitch, slow ankle roll) forward walk, made by naowalk tune (2026-12-24):
#   naowalk tune --scenario forward --robot-type 2 --params walk_forward_ga --budget-s 600 --threads 2 --out runs/type2
# scenario forward; search generation 26's best (generations 0..44, 4320 walks), the most robust of 8
# candidates on 10 selection seeds (3001..): mean 0.8274 m/s, 0 falls.
# validated on 20 fresh seeds (1001..) with the search's noise: mean 0.8353 m/s, min 0.7968, 0 falls.
# 4420 walks in 580 s. On a real rcssserver3d 0.7.3 (the README's server, naowalk agent --walks 6
# on one connection): 0.788, 0.850, 0.856, 0.842, 0.816, 0.856 m/s, no fall (type 0's GA walk
# fell in 4 of 6 there); naowalk predicts 0.849 m/s.
step_x_m: 0.09243494927441658
step_y_m: 0.003265574039864095
step_theta_rad: -0.00028512562678235237
z_swing_m: 0.0533448735671186
t_ss_s: 0.10077429899599977
ti_to_rad: 0.13278910792953155
a_z_m: 0.007680839427159383
a_to_rad: 0.02411380345519349
t_ds_s: 0
z0_torso_m: 0.34987356886283694
foot_separation_m: 0.11
arm_swing_rad: 0.21609611930171346
t_init_s: 0.26559009610257983
init_com_shift: 0.2
max_step_x_m: 0.12
min_step_x_m: -0.05
max_step_y_m: 0.05
max_step_theta_rad: 0.4
min_foot_separation_m: 0.09
max_foot_separation_m: 0.2
ramp_step_x_m: 0.012292789309144011
ramp_step_y_m: 0.01
ramp_step_theta_rad: 0.1
lqr_q_x: 2000
lqr_q_xdot: 20
lqr_q_theta: 200
lqr_q_thetadot: 2
lqr_q_int_x: 500
lqr_q_int_theta: 50
lqr_r_zmp: 1
lqr_r_thetaddot: 0.001
kf_process_x_m: 1e-04
kf_process_xdot_mps: 0.005
kf_process_theta_rad: 1e-04
kf_process_thetadot_radps: 0.005
kf_meas_x_m: 0.005
kf_meas_theta_rad: 0.02
feedback_gain: 0.5
max_zmp_correction_m: 0.03
tilt_filter_tau_s: 0.5
heading_gain: 0.12009869463531858
footstep_cp_gain: 0
max_footstep_cp_m: 0.04
servo_kp_per_s: 34.03860159985912
servo_latency_compensation: true
robot_type: 2
