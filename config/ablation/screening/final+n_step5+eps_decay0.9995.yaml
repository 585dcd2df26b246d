# Screening row of the README ("What we measured on the way"): 5-step
# returns (the one change that converged sooner in every world) with epsilon
# decaying by 0.9995 per step instead of Table II's 0.999 (its floor of 0.05
# after about 6,000 steps instead of 3,000), and the shipped target period
# of 1000 learning steps.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+n_step5+eps_decay0.9995.yaml --out DIR
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 5
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.9995
reward:
  goal: 1000.0
