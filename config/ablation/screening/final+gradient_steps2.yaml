# Screening row of the README ("What we measured on the way"): the shipped
# config/agent.yaml with two gradient steps (two sampled batches) per control
# step instead of one: each stored transition is replayed about 256 times
# instead of 128. The opposite of final+learn_every2 (half the replay ratio),
# which learnt later and dipped lower in every world. The target copy stays
# every 1000 gradient steps (500 control steps). Twice the training step's
# cost per control step. The paper gives no learning frequency.
# Measured on seeds 6-10, where the shipped configuration had its lowest
# post-convergence windows:
#   bash scripts/ablation.sh --seeds "6 7 8 9 10" screening/final+gradient_steps2
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 3
  gradient_steps: 2
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
reward:
  goal: 1000.0
