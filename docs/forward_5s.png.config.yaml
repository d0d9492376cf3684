# effective configuration of this naowalk walk run
seed: 1
scenario: forward
seconds: 10
controller: paper
start:
  x_m: -10
  y_m: 0
  yaw_rad: 0
walk_params:
  step_x_m: 0.1170021419472189
  step_y_m: -0.0013303573184416245
  step_theta_rad: 0.0010459899452028767
  z_swing_m: 0.05984735826511417
  t_ss_s: 0.1079573668337458
  ti_to_rad: 0.17463121774876078
  a_z_m: 0.00781926131547074
  a_to_rad: 0.01792747502822732
  t_ds_s: 0
  z0_torso_m: 0.35038544248406894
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
  ramp_step_x_m: 0.01196902625448805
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
  heading_gain: 0.30687910259214224
  servo_kp_per_s: 32.3975825405994
  servo_latency_compensation: true
  robot_type: 0
world:
  timing: simspark
  physics:
    step_s: 0.02
    substeps: 1
    stepper: world_step
    quickstep_iterations: 20
    gravity_mps2: -9.81
    world_cfm: 1e-05
    world_erp: 0.2
    auto_disable: true
    contact_surface_layer_m: 0.001
    max_contacts_per_pair: 4
    contact_mu: .inf
    contact_soft_erp: 0.4
    contact_soft_cfm: 1e-04
    contact_slip: 0.005
    linear_drag: 0.01
    angular_drag: 0.01
    self_collision: false
    joint_stop_erp: 0.8
    joint_stop_cfm: 1e-08
    joint_cfm: 1e-08
    joint_fudge_factor: 1e-05
    joint_bounce: 1
  servo:
    kp_per_s: 40
    kd: 0
    gate_at_limits: true
  sensors:
    quantize_like_simspark: true
    foot_links: [lfoot, rfoot]
    torso_link: torso
    noise:
      joint_angle_rad: 0
      joint_rate_radps: 0
      gyro_radps: 0
      accel_mps2: 0
      foot_force_n: 0
  fall:
    min_torso_height_m: 0.25
    min_torso_up_z: 0.6
noise:
  sensors:
    joint_angle_rad: 0
    joint_rate_radps: 0
    gyro_radps: 0
    accel_mps2: 0
    foot_force_n: 0
  beam:
    xy_m: 0
    yaw_rad: 0
