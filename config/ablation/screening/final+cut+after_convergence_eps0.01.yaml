# Screening row of the README ("What we measured on the way", session 18): the
# shipped configuration with the cut for the whole run and epsilon's floor
# 0.01 from the run's first goal on. Seeds 1-10:
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+cut+after_convergence_eps0.01.yaml --out DIR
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
    epsilon_end: 0.01
    from_goals: 1
reward:
  goal: 1000.0
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
