# Screening row of the README ("What we measured on the way", session 22):
# the shipped switch at the 1st goal (5-step returns, a target copy every 500
# learning steps), exploratory actions held (hold_max 50) until the 20th goal,
# and from the 20th goal on epsilon's floor at 0.02 (exploration.late_end)
# with epsilon started again from 0.5 after 10 training episodes in a row
# without a goal (exploration.restart_after, restart_from_goals): the
# session-21 lead (final+hold50_until20+after20_eps0.02+restart10_from20)
# without moving the switch, whose 5-step returns carry first goals back
# sooner (U and discrete converge earlier).
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --worlds "u_shape discrete mixed2 mixed1" \
#     --config config/ablation/screening/final+hold50_until20+late_eps0.02_from20+restart10_from20.yaml --out DIR
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 3
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
    hold_max: 50
    hold_until_goals: 20
    late_end: 0.02
    late_end_from_goals: 20
    restart_after: 10
    restart_epsilon: 0.5
    restart_from_goals: 20
  after_convergence:
    n_step: 5
    target_update_every: 500
    from_goals: 1
reward:
  goal: 1000.0
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
