# Robustness refinement after configs/ga_forward.yaml, in SimSpark's timing. The main GA keeps
# its elites without re-evaluating them (as the paper does), so its best genome is partly a
# lucky draw of 3 noisy walks. This second, short GA searches near it with 6 noisy walks per
# candidate and re-evaluates its elites with fresh seeds every generation, so that robustness
# is selected; beside the paper's eight genes it tunes the agent-side servo gain, the share of
# LQG feedback, the walking height and the arm swing.
# Run: naowalk optimize --scenario forward --config configs/ga_forward_refine.yaml \
#        --params configs/walk_forward_ga.yaml --out runs/refine
algorithm: ga
population: 16
generations: 20
seed: 2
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
  - {name: step_x_m,       min: 0.075,  max: 0.11,  initial: 0.09233624902461389}
  - {name: step_y_m,       min: -0.015, max: 0.015, initial: -0.0018872910476038784}
  - {name: step_theta_rad, min: -0.03,  max: 0.03,  initial: 0.0029329117778372216}
  - {name: z_swing_m,      min: 0.03,   max: 0.06,  initial: 0.058059865117870944}
  - {name: t_ss_s,         min: 0.10,   max: 0.14,  initial: 0.11214359084624685}
  - {name: ti_to_rad,      min: 0.0,    max: 0.2,   initial: 0.10598358357947778}
  - {name: a_z_m,          min: 0.0,    max: 0.015, initial: 0.0079917085422984615}
  - {name: a_to_rad,       min: 0.0,    max: 0.06,  initial: 0.031497807347473178}
  - {name: servo_kp_per_s, min: 30,     max: 50,    initial: 40}
  - {name: feedback_gain,  min: 0.2,    max: 0.8,   initial: 0.5}
  - {name: z0_torso_m,     min: 0.335,  max: 0.36,  initial: 0.355}
  - {name: arm_swing_rad,  min: 0.0,    max: 0.4,   initial: 0.2}
