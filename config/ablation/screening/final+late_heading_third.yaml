# Screening row of the README ("What we measured on the way", session 22):
# the shipped configuration with Eq. 5's constants written as integers three
# times larger (C 3, r_goal 3000, r_collide -600) and the learning scale
# divided by three (1/600), which learns exactly what the shipped one learns,
# and C dropped to 1 (a third) from the episode after the run's first goal on
# (reward.late_heading): the full heading term leads a run to its first goal,
# a third of it pays less for long ways that face the goal and for waiting in
# front of a wall (session 19's heading_third, for the whole run, delayed first
# goals).
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --worlds "u_shape mixed2" \
#     --config config/ablation/screening/final+late_heading_third.yaml --out DIR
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
  heading: 3.0
  goal: 3000.0
  collision: -600.0
  scale: 0.0016666666666666668
  late_heading: 1.0
  late_heading_from_goals: 1
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
