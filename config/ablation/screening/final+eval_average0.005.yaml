# Screening row of the README ("What we measured on the way", session 20): the
# shipped configuration whose greedy evaluations, and so its kept network, use
# an exponential moving average of the online network, weight 0.005 per
# gradient step (agent.eval_average); training still acts with the online one.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+eval_average0.005.yaml --out DIR
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 3
  eval_average: 0.005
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
