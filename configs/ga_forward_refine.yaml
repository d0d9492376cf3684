# Robustness refinement after configs/ga_forward.yaml. The main GA keeps its elites without
# re-evaluating them, so its best genomes are partly lucky draws of 3 noisy walks; the fastest
# ones fall in 5-15% of fresh seeds. This second, short GA searches near them with 6 noisy
# walks per candidate, so that a fall in any of them costs 100/6 on the mean.
# Run: naowalk optimize --scenario forward --config configs/ga_forward_refine.yaml --out runs/refine
algorithm: ga
population: 16
generations: 15
seed: 2
threads: 0
evaluations_per_candidate: 6
ga:
  elite_count: 1
  tournament_size: 3
  crossover_rate: 0.9
  blend_alpha: 0.3
  mutation_rate: 0.3
  mutation_sigma_fraction: 0.1
# initial = generation 6's best of the main run with step_x lowered to 0.09 m.
bounds:
  - {name: step_x_m,       min: 0.07,   max: 0.11,  initial: 0.09}
  - {name: step_y_m,       min: -0.01,  max: 0.015, initial: 0.0071030616224969055}
  - {name: step_theta_rad, min: -0.03,  max: 0.03,  initial: 0.0017080474180450333}
  - {name: z_swing_m,      min: 0.02,   max: 0.05,  initial: 0.043018900102971644}
  - {name: t_ss_s,         min: 0.12,   max: 0.16,  initial: 0.13027789088373692}
  - {name: ti_to_rad,      min: 0.0,    max: 0.2,   initial: 0.086752531356478077}
  - {name: a_z_m,          min: 0.0,    max: 0.015, initial: 0.0087493236020270947}
  - {name: a_to_rad,       min: 0.0,    max: 0.04,  initial: 0.015525300224131811}
