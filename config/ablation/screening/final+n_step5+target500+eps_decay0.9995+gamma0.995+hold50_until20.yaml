# Screening row of the README ("What we measured on the way"): the
# final+n_step5+target500+eps_decay0.9995+gamma0.995 row (no window below
# 70 % on seeds 1-10, but one trapped mixed2 seed and long U routes) with
# exploratory actions held for n steps, P(n) ~ n^-2 on 1..50, until 20
# training episodes have reached the goal, plain epsilon-greedy after
# (exploration.hold_max: 50, hold_until_goals: 20; Dabney, Ostrovski and
# Barreto 2021): held exploration found the shorter routes (the hold50 rows),
# but held for the whole run it costs collisions.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+n_step5+target500+eps_decay0.9995+gamma0.995+hold50_until20.yaml --out DIR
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
