# Screening row of the README ("What we measured on the way"): the shipped
# config/agent.yaml with one learning step every 2 control steps instead of
# every step. With batch 128 and a step every control step, each stored
# transition is replayed about 128 times on average; every 2 steps halves that
# replay ratio (and about halves a run's time, 80 % of which is the training
# step). The target copy stays every 1000 learning steps (2000 control steps).
# The paper gives no learning frequency.
# Measured on seeds 6-10, where the shipped configuration had its lowest
# post-convergence windows:
#   bash scripts/ablation.sh --seeds "6 7 8 9 10" screening/final+learn_every2
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 3
  learn_every: 2
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
reward:
  goal: 1000.0
