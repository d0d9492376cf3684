ball:
  enabled: true
  radius_m: 0.05
  angular_drag: 1.0e-4
  ground_contact: {mu: .inf, bounce: 0.5, bounce_min_speed_mps: 0.2}
  robot_contact:
    soft_cfm: 0.03
