# Screening row of the README ("What we measured on the way"): the shipped
# config/agent.yaml with 5-step returns instead of 3. Three steps were the
# change that carried the most (the ablation's final-n_step3 row); five carry
# a collision's penalty and the goal's reward two control steps further back.
# Measured on seeds 6-10, where the shipped configuration had its lowest
# post-convergence windows:
#   bash scripts/ablation.sh --seeds "6 7 8 9 10" screening/final+n_step5
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 5
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
reward:
  goal: 1000.0
