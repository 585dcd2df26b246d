# Screening row of the README ("What we measured on the way"): the
# final+n_step5+target500+eps_decay0.9995 row (every goal met in discrete and
# mixed1 on seeds 1-10; a trap in mixed2, long U routes) with exploratory
# actions held for n steps, P(n) ~ n^-2 on 1..50 (exploration.hold_max: 50;
# Dabney, Ostrovski and Barreto 2021), a hold starting with probability
# epsilon / 2.77 (exploration.hold_keeps_share) so that the share of
# exploratory steps stays epsilon: the same amount of exploration, in dashes
# and turns of several steps instead of single-step dither.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+n_step5+target500+eps_decay0.9995+hold50share.yaml --out DIR
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 5
  target_update_every: 500
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.9995
    hold_max: 50
    hold_keeps_share: true
reward:
  goal: 1000.0
