# Screening row of the README ("What we measured on the way"): the shipped
# config/agent.yaml with exploration ending at epsilon 0.01 instead of 0.05
# (the paper gives no floor). After converging, the shipped runs' dips were
# mostly collisions (mixed2 seed 6: 15 of 25 episodes, 125-150), which a
# random action near an obstacle causes; 0.01 is Rainbow's floor (Hessel et
# al. 2018). With decay 0.999 per step, epsilon reaches 0.01 after ~4,600
# steps (0.05 after ~3,000).
# Measured on seeds 6-10, where the shipped configuration had its lowest
# post-convergence windows:
#   bash scripts/ablation.sh --seeds "6 7 8 9 10" screening/final+eps_end0.01
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 3
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
    end: 0.01
reward:
  goal: 1000.0
