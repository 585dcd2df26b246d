# Screening row of the README ("What we measured on the way"): the
# final+n_step5+target500+eps_decay0.9995 row (every goal met in discrete and
# mixed1 on seeds 1-10; a trap in mixed2, long U routes) with r_goal = 3000
# instead of 1000 (the paper gives no value, only "a positive integer").
# Gamma stays 0.99, the discount under which the shipped runs learnt the
# shortest U routes; the larger goal outweighs the heading stream
# (C / (1 - gamma) = 100) over mixed2's 260-step paths (0.99^260 x 3000 = 220;
# with 1000: 73) and widens the value gap between a short and a long route
# threefold: (0.99^165 - 0.99^215) x (r_goal - 100) = 218 against 67.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+n_step5+target500+eps_decay0.9995+goal3000.yaml --out DIR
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
  goal: 3000.0
