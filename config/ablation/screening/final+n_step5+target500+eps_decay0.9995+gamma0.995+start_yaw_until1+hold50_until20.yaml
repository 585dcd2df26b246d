# Screening row of the README ("What we measured on the way"): the
# final+n_step5+target500+eps_decay0.9995+gamma0.995 row (no window below
# 70 % on seeds 1-10, but one trapped mixed2 seed and long U routes) with
# every training episode starting at a random heading, uniform in [-pi, pi]
# (trainer.start_yaw_spread; the start position and the greedy evaluations
# stay the task's) until the first training episode that reaches the goal
# (trainer.start_yaw_until_goals: 1), after which every episode starts at the
# task's pose: exploring starts for as long as the trap can hold. And until
# 20 training episodes reached the goal, exploratory actions are held for n
# steps, P(n) ~ n^-2 on 1..50 (exploration.hold_max: 50, hold_until_goals: 20;
# Dabney, Ostrovski and Barreto 2021), plain epsilon-greedy after: held
# exploration found the shorter routes (the hold50 rows), but held for the
# whole run it costs collisions.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+n_step5+target500+eps_decay0.9995+gamma0.995+start_yaw_until1+hold50_until20.yaml --out DIR
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.995
  n_step: 5
  target_update_every: 500
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.9995
    hold_max: 50
    hold_until_goals: 20
reward:
  goal: 1000.0
trainer:
  start_yaw_spread: 3.141592653589793
  start_yaw_until_goals: 1
