# Robot type 3's forward walk, made by naowalk tune (2026-12-24):
#   naowalk tune --scenario forward --robot-type 3 --params walk_forward_ga --budget-s 600 --threads 2 --out runs/type3
# scenario forward; search generation 6's best (generations 0..6, 672 walks), the most robust of 7
# candidates on 10 selection seeds (3001..): mean 0.8171 m/s, 0 falls.
# validated on 20 fresh seeds (1001..) with the search's noise: mean 0.8182 m/s, min 0.7594, 0 falls.
# 762 walks in 482 s (the machine shared). On a real rcssserver3d 0.7.3 (the README's server,
# naowalk agent --walks 5 on one connection): 0.816, 0.825, 0.831, 0.832, 0.826 m/s, no fall;
# naowalk predicts 0.820 m/s.
step_x_m: 0.11074585345262702
step_y_m: -0.0005600189734038703
step_theta_rad: 4.892873380758431e-05
z_swing_m: 0.05301834204113084
t_ss_s: 0.1109585537848966
ti_to_rad: 0.1476335005493428
a_z_m: 0.006064315702385821
a_to_rad: 0.017113431599366437
t_ds_s: 0
z0_torso_m: 0.351878985019733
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
ramp_step_x_m: 0.014179370937054587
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
heading_gain: 0.3261143581148808
servo_kp_per_s: 37.788202075142124
servo_latency_compensation: true
robot_type: 3
