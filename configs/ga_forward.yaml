# The paper's optimisation of the forward walk (Kasaei, Lau, Pereira, RoboCup 2019, section
# "Result"): a GA over the eight walk parameters, each candidate walked 3 times with different
# noise (configs/noise_ga.yaml) and scored by the mean of f = -|dX| + |dY| + 100 fell.
# 40 candidates x 300 generations x 3 evaluations, minus the elites that are not re-evaluated:
# about 35 000 simulated walks (~12 000 candidates). Schema: tools/optimize/optimizer_config.h.
# Run: naowalk optimize --scenario forward --config configs/ga_forward.yaml --out runs/forward
algorithm: ga
population: 40
generations: 300
seed: 1
threads: 0                       # 0 = all hardware threads; does not change results
evaluations_per_candidate: 3     # paper: 3 noisy evaluations, fitness = their mean
ga:
  elite_count: 2
  tournament_size: 3
  crossover_rate: 0.9
  blend_alpha: 0.5
  mutation_rate: 0.2
  mutation_sigma_fraction: 0.1
# Genome order; names are WalkParams fields; ranges for a SimSpark Nao, inside the fields' own
# ranges (walk/walk_params.cc). The run in SimSpark's timing starts from the previous GA set
# (tuned with the ideal servo) and widens the two bounds that set sat on (t_ss_s, z_swing_m).
bounds:
  - {name: step_x_m,       min: 0.0,   max: 0.12,  initial: 0.0948}  # m per step
  - {name: step_y_m,       min: -0.02, max: 0.02,  initial: 0.0076}  # m per step, + left
  - {name: step_theta_rad, min: -0.1,  max: 0.1,   initial: 0.0}     # rad per step, + left
  - {name: z_swing_m,      min: 0.005, max: 0.06,  initial: 0.0487}  # m, swing apex
  - {name: t_ss_s,         min: 0.10,  max: 0.4,   initial: 0.12}    # s, single support
  - {name: ti_to_rad,      min: -0.05, max: 0.25,  initial: 0.0935}  # rad, torso inclination
  - {name: a_z_m,          min: 0.0,   max: 0.015, initial: 0.0077}  # m, COM height amplitude
  - {name: a_to_rad,       min: 0.0,   max: 0.08,  initial: 0.023}   # rad, torso pitch amplitude
