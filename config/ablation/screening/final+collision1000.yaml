# Screening row of the README ("What we measured on the way"): the shipped
# config/agent.yaml with r_collide = -1000 instead of -200 (the paper gives
# none: "a negative integer"). With r_goal = 1000 and -200, a shortcut that
# saves 20 steps (worth about 1000 * (1 - 0.99^20) = 180) pays for a 15 %
# risk of colliding (15 % of 1200); the dips after converging were mostly
# collisions. -1000 keeps ROBOTIS' symmetric goal/collision pair (200/-200)
# at our goal's scale.
# Measured on seeds 6-10, where the shipped configuration had its lowest
# post-convergence windows:
#   bash scripts/ablation.sh --seeds "6 7 8 9 10" screening/final+collision1000
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 3
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
reward:
  goal: 1000.0
  collision: -1000.0
