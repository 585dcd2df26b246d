# Screening row of the README ("What we measured on the way", session 20): the
# shipped configuration learning from Eq. 5 plus potential-based shaping by
# the geodesic distance to the goal (reward.shaping: geodesic, weight 50 reward
# units per metre; Ng et al. 1999; the records keep Eq. 5's return), without the hindsight rescue.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+geodesic50.yaml --out DIR
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 3
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
  after_convergence:
    n_step: 5
    target_update_every: 500
    from_goals: 1
reward:
  goal: 1000.0
  shaping: geodesic
  shaping_weight: 50.0
trainer:                       # no hindsight rescue: its relabelled goals have no geodesic field
  hindsight_until_goals: null
  hindsight_after_misses: 100
