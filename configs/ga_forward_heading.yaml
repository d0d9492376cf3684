# Forward GA with the heading hold (walk param heading_gain, not in the paper), in SimSpark's
# timing. It starts from configs/walk_forward_ga.yaml's GA set with heading_gain 0.2 and no
# open-loop turn, evaluates each candidate on 6 noisy walks and re-evaluates the elites with
# fresh seeds every generation, so robustness is selected. Genes: the paper's eight, the heading
# gain, the servo gain, the step ramp and the walking height.
# Run: naowalk optimize --scenario forward --config configs/ga_forward_heading.yaml \
#        --params START.yaml --out runs/heading
algorithm: ga
population: 24
generations: 80
seed: 3
threads: 0
evaluations_per_candidate: 6
ga:
  elite_count: 2
  reevaluate_elites: true
  tournament_size: 3
  crossover_rate: 0.9
  blend_alpha: 0.3
  mutation_rate: 0.3
  mutation_sigma_fraction: 0.1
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
  - {name: ramp_step_x_m,  min: 0.005,  max: 0.03,  initial: 0.01}
  - {name: z0_torso_m,     min: 0.335,  max: 0.36,  initial: 0.355}
