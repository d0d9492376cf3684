# Omnidirectional speed map (README, tools/scripts/speed_map.sh): GA for the fastest stable walk
# left in SimSpark's timing. 3 noisy walks per candidate, elites re-evaluated with fresh
# seeds every generation. Genes: the paper's eight, the heading hold and the servo gain.
algorithm: ga
population: 16
generations: 25
seed: 11
threads: 0
evaluations_per_candidate: 3
ga:
  elite_count: 2
  reevaluate_elites: true
  tournament_size: 3
  crossover_rate: 0.9
  blend_alpha: 0.3
  mutation_rate: 0.3
  mutation_sigma_fraction: 0.1
bounds:
  - {name: step_x_m,       min: -0.02, max: 0.02, initial: 0}
  - {name: step_y_m,       min: 0.01, max: 0.08, initial: 0.04}
  - {name: step_theta_rad, min: -0.02, max: 0.02, initial: 0}
  - {name: z_swing_m,      min: 0.01, max: 0.06, initial: 0.035}
  - {name: t_ss_s,         min: 0.10, max: 0.30, initial: 0.14}
  - {name: ti_to_rad,      min: -0.1, max: 0.2,  initial: 0.09}
  - {name: a_z_m,          min: 0.0,  max: 0.015, initial: 0.005}
  - {name: a_to_rad,       min: 0.0,  max: 0.06, initial: 0.01}
  - {name: heading_gain,   min: 0.0,  max: 0.5,  initial: 0.2}
  - {name: servo_kp_per_s, min: 30,   max: 50,   initial: 45}
