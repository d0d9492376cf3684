# The paper's engine over the widened limits (walk/walk_params.cc): plain CMA-ES as
# configs/cma_forward_plain.yaml, 13 genes (feedback_gain added), longer steps, shorter single
# supports, higher swings and servo gains. Against configs/cma_forward_cp.yaml, the same search
# with the capture-point footsteps' two genes, on the same budget, start and seed:
#   naowalk tune --scenario forward --config configs/cma_forward_wide.yaml --budget-s 900 --out runs/wide
algorithm: cma_es
population: 16
generations: 1000
evaluation_budget: 0
seed: 3
threads: 0
evaluations_per_candidate: 6
cma_es:
  initial_sigma_fraction: 0.15
bounds:
  - {name: step_x_m,       min: 0.075,  max: 0.16,  initial: 0.09233624902461389}
  - {name: step_y_m,       min: -0.015, max: 0.015, initial: -0.0018872910476038784}
  - {name: step_theta_rad, min: -0.01,  max: 0.01,  initial: 0}
  - {name: z_swing_m,      min: 0.03,   max: 0.08,  initial: 0.058059865117870944}
  - {name: t_ss_s,         min: 0.06,   max: 0.14,  initial: 0.11214359084624685}
  - {name: ti_to_rad,      min: 0.0,    max: 0.2,   initial: 0.10598358357947778}
  - {name: a_z_m,          min: 0.0,    max: 0.015, initial: 0.0079917085422984615}
  - {name: a_to_rad,       min: 0.0,    max: 0.06,  initial: 0.031497807347473178}
  - {name: heading_gain,   min: 0.0,    max: 0.5,   initial: 0.2}
  - {name: servo_kp_per_s, min: 30,     max: 90,    initial: 40}
  - {name: feedback_gain,  min: 0.2,    max: 0.8,   initial: 0.5}
  - {name: ramp_step_x_m,  min: 0.005,  max: 0.03,  initial: 0.01}
  - {name: z0_torso_m,     min: 0.335,  max: 0.36,  initial: 0.355}
