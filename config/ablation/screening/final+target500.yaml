# Screening row of the README ("What we measured on the way"): the shipped
# config/agent.yaml with the target network copied every 500 learning steps
# instead of every 1000 (a faster-moving bootstrap target: faster value propagation,
# against the slow U-world convergence).
# Measured on seeds 6-10, where the shipped configuration had its lowest
# post-convergence windows:
#   bash scripts/ablation.sh --seeds "6 7 8 9 10" screening/final+target500
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 3
  target_update_every: 500
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
reward:
  goal: 1000.0
