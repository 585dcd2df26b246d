# Screening row of the README ("What we measured on the way"): the
# final+n_step5+target500+eps_decay0.9995+gamma0.995 row (no window below
# 70 % in any world, one mixed2 seed caught in the heading-reward trap) with
# epsilon falling linearly from 1 to 0.05 over 10,000 steps instead of
# exponentially (0.9995 per step falls below 0.3 after 2,400 steps; the
# linear schedule stays above it for 7,400), as Mnih et al. (2015) anneal it.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+n_step5+target500+eps_linear10k+gamma0.995.yaml --out DIR
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.995
  n_step: 5
  target_update_every: 500
  replay:
    capacity: 100000
  exploration:
    kind: linear
    unit: step
    duration: 10000
reward:
  goal: 1000.0
