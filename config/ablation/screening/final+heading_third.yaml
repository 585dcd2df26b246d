# Screening row of the README ("What we measured on the way", session 19): the
# shipped configuration with Eq. 5's goal and collision terms both x3 against
# the heading term C (r_goal 3000, r_collide -600, C 1: all integers, as the paper
# asks), and the learning scale divided by as much, so that the goal and the
# collision weigh in learning what they weigh shipped and only C shrinks.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+heading_third.yaml --out DIR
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
  goal: 3000.0
  collision: -600.0
  scale: 0.0016666666666666668
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
