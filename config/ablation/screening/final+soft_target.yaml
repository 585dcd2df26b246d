# Screening row of the README ("What we measured on the way"): the shipped
# config/agent.yaml plus soft (Polyak) target updates: target <- 0.002 *
# online + 0.998 * target after every learning step, instead of a hard copy
# every 1000 (the same mean lag, 500 learning steps, without the jump).
# Measured on seeds 6-10, where the shipped configuration had its lowest
# post-convergence windows:
#   bash scripts/ablation.sh --seeds "6 7 8 9 10" screening/final+soft_target
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 3
  target_update_every: 1
  target_tau: 0.002
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
reward:
  goal: 1000.0
