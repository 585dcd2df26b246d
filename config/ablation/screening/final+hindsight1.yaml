# Screening row of the README ("What we measured on the way", session 17): the
# shipped configuration with hindsight relabelling (Andrychowicz et al. 2017,
# the "final" strategy) until the run's first goal: each training episode
# that missed the goal is stored a second time, as if the goal had been where
# it ended, so that the buffer holds goal rewards before the task's goal is
# found (the heading-reward trap, README "What the trap is").
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+hindsight1.yaml --out DIR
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
