# Screening row of the README ("What we measured on the way", session 21): the
# shipped configuration with a training episode's last transition at the step
# limit stored as terminal (trainer.timeout_terminal): no bootstrapping past
# the timeout, so the heading-reward trap is no longer worth C / (1 - gamma).
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --worlds "mixed2 u_shape discrete mixed1" \
#     --config config/ablation/screening/final+timeout_terminal.yaml --out DIR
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
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
  timeout_terminal: true
