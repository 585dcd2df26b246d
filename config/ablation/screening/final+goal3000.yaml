# Screening row of the README ("What we measured on the way", session 18): the
# shipped configuration with r_goal 3000 instead of 1000. mixed2, seeds
# 1-10 and 21-30:
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling --worlds mixed2 \
#     --seeds "1 2 3 4 5 6 7 8 9 10 21 22 23 24 25 26 27 28 29 30" \
#     --config config/ablation/screening/final+goal3000.yaml --out DIR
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
  goal: 3000.0
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
