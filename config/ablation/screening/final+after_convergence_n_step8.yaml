# Screening row of the README ("What we measured on the way", session 20): the
# shipped configuration with 8-step returns instead of 5 from the run's first
# goal on (agent.after_convergence.n_step): uncorrected returns value the
# epsilon-greedy behaviour, the longer the more, which keeps away from walls.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+after_convergence_n_step8.yaml --out DIR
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
    n_step: 8
    target_update_every: 500
    from_goals: 1
reward:
  goal: 1000.0
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
