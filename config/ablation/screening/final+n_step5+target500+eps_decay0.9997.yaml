# Screening row of the README ("What we measured on the way"): the
# final+n_step5+target500+eps_decay0.9995 row (no trap left in U, one in
# mixed2) with epsilon decaying more slowly still, by 0.9997 per step, so
# that it reaches its floor of 0.05 after about 10,000 steps (0.9995: 6,000;
# Table II's 0.999: 3,000).
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+n_step5+target500+eps_decay0.9997.yaml --out DIR
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 5
  target_update_every: 500
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.9997
reward:
  goal: 1000.0
