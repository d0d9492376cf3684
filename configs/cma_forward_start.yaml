# CMA-ES on the forward walk with the start's genes too (issue 32): the GA walk reaches its
# steady 0.90 m/s only after 2 s (1.02 m in the first 2 s, FC Portugal's Walk 1.44 m), so the
# Initialize phase (t_init_s, init_com_shift) and the step ramp (ramp_step_x_m, to 0.04 m a step)
# are searched with the plain set's genes and bounds (configs/cma_forward_plain.yaml).
algorithm: cma_es
population: 16
generations: 1000
evaluation_budget: 11520
seed: 3
threads: 0
evaluations_per_candidate: 6
cma_es:
  initial_sigma_fraction: 0.15
bounds:
  - {name: step_x_m,       min: 0.075,  max: 0.12,  initial: 0.09233624902461389}
  - {name: step_y_m,       min: -0.015, max: 0.015, initial: -0.0018872910476038784}
  - {name: step_theta_rad, min: -0.01,  max: 0.01,  initial: 0}
  - {name: z_swing_m,      min: 0.03,   max: 0.06,  initial: 0.058059865117870944}
  - {name: t_ss_s,         min: 0.10,   max: 0.14,  initial: 0.11214359084624685}
  - {name: ti_to_rad,      min: 0.0,    max: 0.2,   initial: 0.10598358357947778}
  - {name: a_z_m,          min: 0.0,    max: 0.015, initial: 0.0079917085422984615}
  - {name: a_to_rad,       min: 0.0,    max: 0.06,  initial: 0.031497807347473178}
  - {name: heading_gain,   min: 0.0,    max: 0.5,   initial: 0.2}
  - {name: servo_kp_per_s, min: 30,     max: 50,    initial: 40}
  - {name: ramp_step_x_m,  min: 0.005,  max: 0.04,  initial: 0.012}
  - {name: t_init_s,       min: 0.15,   max: 0.5,   initial: 0.27}
  - {name: init_com_shift, min: 0.0,    max: 0.6,   initial: 0.2}
  - {name: z0_torso_m,     min: 0.335,  max: 0.36,  initial: 0.355}
