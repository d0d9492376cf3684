# SimSpark's physics for the Nao (rcssserver3d 0.7.3; ../shared/reference/nao_simspark.md §1.7,
# §1.8, §2). These are also the built-in defaults: a run with this file and a run without it are
# identical. Change a value only as a documented experiment; speeds are then not comparable with
# the paper's.
# simspark: the controller sends joint velocities that first act one cycle after they are sent,
#   the accelerometer is one cycle older than the other perceptors, no joint rates are sent
#   (SimSpark's agent loop; the servo runs on the controller's side).
# ideal: an in-world servo on the true joint angle, acting in the same step (not SimSpark).
timing: simspark
physics:
  step_s: 0.02                 # the control period, only 0.02: one dWorldStep per cycle (SimSpark main.cpp)
  substeps: 1                  # option: >1 splits the cycle into ODE steps of step_s / substeps (not SimSpark)
  stepper: world_step          # world_step (SimSpark) | quick_step (option; diverges at 0.02 s)
  quickstep_iterations: 20
  gravity_mps2: -9.81
  world_cfm: 1.0e-5
  world_erp: 0.2               # ODE default, SimSpark does not set it
  auto_disable: true
  contact_surface_layer_m: 0.001
  max_contacts_per_pair: 4
  contact_mu: .inf             # no rsg sets mu: dInfinity
  contact_soft_erp: 0.4        # mix of robot 0.6 and ground 0.2
  contact_soft_cfm: 1.0e-4
  contact_slip: 5.0e-3
  linear_drag: 0.01
  angular_drag: 0.01
  self_collision: false
  joint_stop_erp: 0.8
  joint_stop_cfm: 1.0e-8
  joint_cfm: 1.0e-8
  joint_fudge_factor: 1.0e-5
  joint_bounce: 1.0
servo:                         # the in-world servo of timing: ideal
  kp_per_s: 40.0
  kd: 0.0
  gate_at_limits: true         # SimSpark writes dParamVel only strictly inside the limits
sensors:
  quantize_like_simspark: true # 2 decimals in SimSpark's units (deg, deg/s, m/s^2, N, m)
  foot_links: [lfoot, rfoot]
  torso_link: torso
  noise:                       # Gaussian standard deviations; SimSpark adds none
    joint_angle_rad: 0.0
    joint_rate_radps: 0.0
    gyro_radps: 0.0
    accel_mps2: 0.0
    foot_force_n: 0.0
fall:
  min_torso_height_m: 0.25     # SimSpark's "not standing" height
  min_torso_up_z: 0.6
ball:                          # SimSpark's ball (ball.rsg): at rest at (0, 0, radius_m)
  enabled: false               # off, unlike SimSpark: every golden run and tuned walk has none (naowalk serve turns it on)
  radius_m: 0.042
  mass_kg: 0.026               # a solid sphere
  linear_drag: 0.01
  angular_drag: 5.0e-5
  ground_contact:              # mix of ball and ground
    mu: .inf
    soft_erp: 0.35
    soft_cfm: 0.05
    slip: 0.3025
    bounce: 0.8
    bounce_min_speed_mps: 0.8
  robot_contact:               # mix of ball and any robot geom
    mu: .inf
    soft_erp: 0.55
    soft_cfm: 0.02505
    slip: 0.3025
    bounce: 0.8
    bounce_min_speed_mps: 0.8
self_collision_rule:           # rcssserver3d's (FoulOnSelfCollisions): overlapping limbs freeze their joints
  enabled: true
  tolerance_m: 0.04            # SelfCollisionsTolerance
  frozen_s: 1.0                # SelfCollisionJointFrozenTime
  thaw_s: 2.0                  # SelfCollisionJointThawTime
