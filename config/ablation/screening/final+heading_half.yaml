# Screening row of the README ("What we measured on the way", session 19): the
# shipped configuration with Eq. 5's goal and collision terms both x2 against
# the heading term C (r_goal 2000, r_collide -400, C 1: all integers, as the paper
# asks), and the learning scale divided by as much, so that the goal and the
# collision weigh in learning what they weigh shipped and only C shrinks.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+heading_half.yaml --out DIR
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
  goal: 2000.0
  collision: -400.0
  scale: 0.0025
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
