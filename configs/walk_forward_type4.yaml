# Robot type 4's (toes) forward walk, made by naowalk tune (2026-12-24), below the 0.805 m/s goal:
#   naowalk tune --scenario forward --robot-type 4 --params walk_forward_ga --budget-s 1500 --threads 2 --out runs/type4
# scenario forward; search generation 0's best (generations 0..24, 2400 walks), the most robust of 7
# candidates on 10 selection seeds (3001..): mean 0.7986 m/s, 0 falls.
# validated on 20 fresh seeds (1001..) with the search's noise: mean 0.7860 m/s, min 0.7506, 0 falls.
# 2490 walks in 1465 s (the machine shared with a sanitizer build: 1.7 walks/s). On a real
# rcssserver3d 0.7.3 (the README's server, naowalk agent --walks 5 on one connection): 0.759,
# 0.789, 0.792, 0.810, 0.769 m/s, no fall; naowalk predicts 0.779 m/s. type 0's GA walk falls
# on type 4 in both simulators.
step_x_m: 0.11029143891027304
step_y_m: -0.004521963132721818
step_theta_rad: -0.0015734410601260483
z_swing_m: 0.06
t_ss_s: 0.1
ti_to_rad: 0.17930041236436375
a_z_m: 0.0046009254760096055
a_to_rad: 0.020095783571230305
t_ds_s: 0
z0_torso_m: 0.3505883749495503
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
ramp_step_x_m: 0.018998953522285717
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
heading_gain: 0.33626136347440433
servo_kp_per_s: 30
servo_latency_compensation: true
robot_type: 4
