# Screening row of the README ("What we measured on the way"): 5-step
# returns and the discount gamma = 0.995 on the shipped configuration, with
# its hard target copy every 1000 learning steps and Table II's epsilon decay
# 0.999 per step (the 500-step target period is the one change present in
# every run the heading-reward trap took).
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+n_step5+gamma0.995.yaml --out DIR
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.995
  n_step: 5
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
reward:
  goal: 1000.0
