# Screening row of the README ("What we measured on the way"), seeds 1-3:
#   bash scripts/ablation.sh --seeds "1 2 3" screening/gamma0.99+n_step3+goal1000+replay100k
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 3
  replay:
    capacity: 100000
reward:
  goal: 1000.0
