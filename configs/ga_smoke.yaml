# Smoke-test size of configs/ga_forward.yaml (same bounds): 6 candidates x 3 generations x 3
# evaluations, for the CLI tests (tools/scripts/optimize_cli_test.sh) and quick checks.
algorithm: ga
population: 6
generations: 3
seed: 1
threads: 0                       # 0 = all hardware threads; does not change results
evaluations_per_candidate: 3     # paper: 3 noisy evaluations, fitness = their mean
ga:
  elite_count: 1
  tournament_size: 3
  crossover_rate: 0.9
  blend_alpha: 0.5
  mutation_rate: 0.2
  mutation_sigma_fraction: 0.1
# Genome order; names are WalkParams fields; ranges for a SimSpark Nao, inside the fields' own
# ranges (walk/walk_params.cc); initial = configs/walk_forward.yaml.
bounds:
  - {name: step_x_m,       min: 0.0,   max: 0.12,  initial: 0.04}   # m per step
  - {name: step_y_m,       min: -0.02, max: 0.02,  initial: 0.0}    # m per step, + left
  - {name: step_theta_rad, min: -0.1,  max: 0.1,   initial: 0.0}    # rad per step, + left
  - {name: z_swing_m,      min: 0.005, max: 0.05,  initial: 0.02}   # m, swing apex
  - {name: t_ss_s,         min: 0.12,  max: 0.4,   initial: 0.25}   # s, single support
  - {name: ti_to_rad,      min: -0.05, max: 0.25,  initial: 0.05}   # rad, torso inclination
  - {name: a_z_m,          min: 0.0,   max: 0.015, initial: 0.005}  # m, COM height amplitude
  - {name: a_to_rad,       min: 0.0,   max: 0.08,  initial: 0.01}   # rad, torso pitch amplitude
