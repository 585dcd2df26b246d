# Screening row of the README ("What we measured on the way", session 20): the
# shipped configuration with epsilon's floor at 0.01 instead of 0.05 from the
# run's first goal on (agent.after_convergence.epsilon_end): a behaviour closer
# to the greedy policy, whose values uncorrected n-step returns learn.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+after_convergence_eps0.01.yaml --out DIR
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
    epsilon_end: 0.01
reward:
  goal: 1000.0
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
