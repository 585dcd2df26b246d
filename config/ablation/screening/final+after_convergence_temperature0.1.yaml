# Screening row of the README ("What we measured on the way", session 21): the
# shipped configuration whose exploratory actions, from the run's first goal
# on, are drawn from the acting network's Boltzmann distribution at
# temperature 0.1 (agent.after_convergence.temperature) instead of uniformly:
# epsilon stays the share of exploratory steps, and actions known to be bad
# (into a wall) are explored less.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+after_convergence_temperature0.1.yaml --out DIR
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
    temperature: 0.1
reward:
  goal: 1000.0
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
