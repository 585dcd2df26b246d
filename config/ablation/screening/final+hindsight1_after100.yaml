# Screening row of the README ("What we measured on the way", session 17): the
# shipped configuration with hindsight relabelling (Andrychowicz et al. 2017,
# the "final" strategy) as a rescue: once 100 training episodes in a row have
# missed the goal and until the run's first goal, each training episode that
# missed is stored a second time, as if the goal had been where it ended, so
# that a run caught in the heading-reward trap (README, "What the trap is")
# learns from goal rewards before it finds the task's goal. A run that finds
# its goal within 100 episodes is the shipped run, episode for episode.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+hindsight1_after100.yaml --out DIR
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
