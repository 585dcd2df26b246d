# Screening row of the README ("What we measured on the way", session 24):
# the shipped configuration (final+hold50_until20+late_eps0.02_from20+restart10_from20)
# with the holds ending at the 10th goal instead of the 20th
# (exploration.hold_until_goals: 10). The holds that find mixed2's short way
# come before the first goal (holds from the first goal on lost it, session
# 23); fewer held episodes after it may let the discrete world's held-out
# seeds converge sooner (episode 113 against the paper's 100). The late floor
# and the restarts still start at the 20th goal.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --seeds "1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20" \
#     --config config/ablation/screening/final+hold50_until10+late_eps0.02_from20+restart10_from20.yaml --out DIR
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
    hold_until_goals: 10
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
