# Screening row of the README ("What we measured on the way"): the shipped
# config/agent.yaml with Adam's learning rate halved, 5e-5 instead of Table II's
# 1e-4 (smaller steps against the dips after convergence).
# Measured on seeds 6-10, where the shipped configuration had its lowest
# post-convergence windows:
#   bash scripts/ablation.sh --seeds "6 7 8 9 10" screening/final+lr5e-5
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 3
  optimizer:
    learning_rate: 5.0e-5
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
reward:
  goal: 1000.0
