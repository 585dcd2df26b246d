# Screening row of the README ("What we measured on the way"): the shipped
# config/agent.yaml plus double DQN (van Hasselt et al. 2016). Measured on seeds 6-10, where the
# shipped configuration had its lowest post-convergence windows:
#   bash scripts/ablation.sh --seeds "6 7 8 9 10" screening/final+double_dqn
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 3
  double_dqn: true
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
reward:
  goal: 1000.0
