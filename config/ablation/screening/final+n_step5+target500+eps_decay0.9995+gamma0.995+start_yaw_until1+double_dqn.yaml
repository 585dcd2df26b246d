# Screening row of the README ("What we measured on the way"): the
# final+n_step5+target500+eps_decay0.9995+gamma0.995 row (no window below
# 70 % on seeds 1-10, but one trapped mixed2 seed and long U routes) with
# every training episode starting at a random heading, uniform in [-pi, pi]
# (trainer.start_yaw_spread; the start position and the greedy evaluations
# stay the task's) until the first training episode that reaches the goal
# (trainer.start_yaw_until_goals: 1), after which every episode starts at the
# task's pose: exploring starts for as long as the trap can hold. And Double
# DQN (agent.double_dqn; van Hasselt et al. 2016) against the overestimated
# value of wandering: a timeout bootstraps, so a bias in max Q of a state the
# wanderer returns to is multiplied by up to 1 / (1 - gamma).
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+n_step5+target500+eps_decay0.9995+gamma0.995+start_yaw_until1+double_dqn.yaml --out DIR
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.995
  n_step: 5
  target_update_every: 500
  double_dqn: true
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.9995
reward:
  goal: 1000.0
trainer:
  start_yaw_spread: 3.141592653589793
  start_yaw_until_goals: 1
