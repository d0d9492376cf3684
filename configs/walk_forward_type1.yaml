# Robot type 1's forward walk, made by naowalk tune (2026-12-24):
#   naowalk tune --scenario forward --robot-type 1 --params walk_forward_ga --budget-s 600 --threads 2 --out runs/type1
# scenario forward; search generation 32's best (generations 0..32, 3168 walks), the most robust of 7
# candidates on 10 selection seeds (3001..): mean 0.8241 m/s, 0 falls.
# validated on 20 fresh seeds (1001..) with the search's noise: mean 0.8189 m/s, min 0.7981, 0 falls.
# 3258 walks in 587 s. On a real rcssserver3d 0.7.3 (the README's server, naowalk agent --walks 5
# on one connection): 0.858, 0.829, 0.802, 0.823, 0.813 m/s, no fall; naowalk predicts 0.841 m/s.
step_x_m: 0.10921242409035345
step_y_m: 0.0015825760917879059
step_theta_rad: -0.0007199041950605115
z_swing_m: 0.05095341224376161
t_ss_s: 0.10922987683147693
ti_to_rad: 0.15844643180749404
a_z_m: 0.006364800353994312
a_to_rad: 0.023142689080463106
t_ds_s: 0
z0_torso_m: 0.3511291653880221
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
ramp_step_x_m: 0.018721584125658604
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
heading_gain: 0.3416570432040705
servo_kp_per_s: 38.33229233452298
servo_latency_compensation: true
robot_type: 1
