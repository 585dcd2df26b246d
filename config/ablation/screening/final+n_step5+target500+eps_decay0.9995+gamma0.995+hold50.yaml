# Screening row of the README ("What we measured on the way"): the
# final+n_step5+target500+eps_decay0.9995+gamma0.995 row (no window below
# 70 % on seeds 1-10, but one trapped mixed2 seed and long U routes) with
# exploratory actions held for n steps, P(n) ~ n^-2 on 1..50 (exploration.hold_max:
# 50; Dabney, Ostrovski and Barreto 2021, "Temporally-extended epsilon-greedy
# exploration"): one epsilon draw drives a straight dash or a turn of several
# steps instead of one step of dither.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+n_step5+target500+eps_decay0.9995+gamma0.995+hold50.yaml --out DIR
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
reward:
  goal: 1000.0
