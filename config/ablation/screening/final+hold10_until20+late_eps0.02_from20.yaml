# Screening row of the README ("What we measured on the way", session 22):
# final+hold50_until20+late_eps0.02_from20 with holds of at most 10 steps
# instead of 50 (a held turn or dash that reaches a wall less often):
# final+hold50_until20 (the shipped switch at the 1st goal, exploratory
# actions held until the 20th goal) with epsilon's floor lowered to 0.02 from
# the 20th goal on (exploration.late_end): the 0.02 floor of
# final+hold50_until20+after20_eps0.02 without moving the shipped switch,
# whose 5-step returns carry a U run's first goals back.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --worlds "u_shape mixed2" \
#     --config config/ablation/screening/final+hold10_until20+late_eps0.02_from20.yaml --out DIR
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 3
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
    hold_max: 10
    hold_until_goals: 20
    late_end: 0.02
    late_end_from_goals: 20
  after_convergence:
    n_step: 5
    target_update_every: 500
    from_goals: 1
reward:
  goal: 1000.0
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
