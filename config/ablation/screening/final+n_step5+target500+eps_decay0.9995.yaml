# Screening row of the README ("What we measured on the way"): the
# final+n_step5+target500 row (fewest dips, but 2 of 40 runs caught in the
# heading-reward trap) with epsilon decaying by 0.9995 per step instead of
# Table II's 0.999, so that it reaches its floor of 0.05 after about 6,000
# steps instead of 3,000: more early exploration against the trap. Measured
# on the two worlds with a U, where the trap took runs:
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling --worlds "u_shape mixed2" \
#     --config config/ablation/screening/final+n_step5+target500+eps_decay0.9995.yaml --out DIR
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
reward:
  goal: 1000.0
