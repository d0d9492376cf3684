# Example ga.yaml for `naowalk optimize`: the paper's GA over the 8 walk parameters
# (Kasaei, Lau, Pereira 2019, section "Result"). Every key except bounds is optional;
# see tools/optimize/optimizer_config.h for defaults and ranges. Units are SI.
algorithm: ga              # ga | cma_es
population: 40             # candidates per generation (CMA-ES lambda)
generations: 300           # including the initial generation
seed: 1                    # all randomness derives from it
threads: 0                 # 0 = all hardware threads; does not change results
evaluations_per_candidate: 3   # paper: 3 noisy evaluations, fitness = mean
ga:
  elite_count: 2
  tournament_size: 3
  crossover_rate: 0.9
  blend_alpha: 0.5         # BLX-alpha
  mutation_rate: 0.2       # per gene
  mutation_sigma_fraction: 0.1   # of (max - min)
cma_es:
  initial_sigma_fraction: 0.3    # of (max - min)
bounds:                    # genome order; initial is optional (all or none)
  - {name: step_x, min: 0.0, max: 0.12, initial: 0.05}             # m per step
  - {name: step_y, min: -0.03, max: 0.03, initial: 0.0}            # m per step
  - {name: step_theta, min: -0.2, max: 0.2, initial: 0.0}          # rad per step
  - {name: z_swing, min: 0.01, max: 0.06, initial: 0.025}          # m
  - {name: t_ss, min: 0.12, max: 0.4, initial: 0.24}               # s, single support
  - {name: torso_inclination, min: -0.1, max: 0.3, initial: 0.05}  # rad
  - {name: a_z, min: 0.0, max: 0.02, initial: 0.005}               # m, COM height amplitude
  - {name: a_torso, min: 0.0, max: 0.1, initial: 0.02}             # rad, torso amplitude
