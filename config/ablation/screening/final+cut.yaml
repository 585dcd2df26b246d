# Screening row of the README ("What we measured on the way", session 18): the
# shipped configuration with n-step returns cut before the first later
# action that is not the greedy one (Watkins's Q(lambda) cut, Sutton and Barto
# 2018, section 12.10), for the whole run. Seeds 1-10, and 21-30 in U and mixed2:
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+cut.yaml --out DIR
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 3
  n_step_cut: exploratory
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
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
