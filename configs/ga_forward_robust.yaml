# Robustness GA for the forward walk with the heading hold, in SimSpark's timing. It starts from
# the best robust genome of configs/ga_forward_heading.yaml (with t_init_s 0.25), walks every
# candidate 10 times under fresh noise and re-evaluates the elites every generation, so that a
# rare fall is seen and selected against. Genes: the paper's eight and six of the engine's own.
# Run: naowalk optimize --scenario forward --config configs/ga_forward_robust.yaml \
#        --params START.yaml --out runs/robust
algorithm: ga
population: 16
generations: 30
seed: 4
threads: 0
evaluations_per_candidate: 10
ga:
  elite_count: 2
  reevaluate_elites: true
  tournament_size: 3
  crossover_rate: 0.9
  blend_alpha: 0.3
  mutation_rate: 0.3
  mutation_sigma_fraction: 0.05
bounds:
  - {name: step_x_m,       min: 0.095,  max: 0.12,  initial: 0.11596239186731815}
  - {name: step_y_m,       min: -0.015, max: 0.015, initial: -0.0016567458314779033}
  - {name: step_theta_rad, min: -0.01,  max: 0.01,  initial: 0.00068666916584781031}
  - {name: z_swing_m,      min: 0.03,   max: 0.06,  initial: 0.058601386715803457}
  - {name: t_ss_s,         min: 0.10,   max: 0.13,  initial: 0.10946199645281587}
  - {name: ti_to_rad,      min: 0.0,    max: 0.25,  initial: 0.17366590764042394}
  - {name: a_z_m,          min: 0.0,    max: 0.015, initial: 0.0077157095295524213}
  - {name: a_to_rad,       min: 0.0,    max: 0.06,  initial: 0.018202071275668086}
  - {name: heading_gain,   min: 0.0,    max: 0.6,   initial: 0.3253789631515952}
  - {name: servo_kp_per_s, min: 28,     max: 50,    initial: 33.396453853237851}
  - {name: ramp_step_x_m,  min: 0.005,  max: 0.03,  initial: 0.011983180972946459}
  - {name: z0_torso_m,     min: 0.335,  max: 0.36,  initial: 0.35109703062644937}
  - {name: t_init_s,       min: 0.15,   max: 0.4,   initial: 0.25}
  - {name: arm_swing_rad,  min: 0.0,    max: 0.5,   initial: 0.2}
