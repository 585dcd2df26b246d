# Screening row of the README ("What we measured on the way", session 18): the
# shipped configuration with PER's alpha 0.4 instead of Schaul et al.'s 0.6
# (the paper gives no value). mixed2, seeds 1-10 and 21-30:
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling --worlds mixed2 \
#     --seeds "1 2 3 4 5 6 7 8 9 10 21 22 23 24 25 26 27 28 29 30" \
#     --config config/ablation/screening/final+alpha0.4.yaml --out DIR
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 3
  replay:
    capacity: 100000
    alpha: 0.4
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
