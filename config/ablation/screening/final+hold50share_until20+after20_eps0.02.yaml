# Screening row of the README ("What we measured on the way", session 21):
# final+hold50_until20+after20_eps0.02 with holds that keep the share of
# exploratory steps at epsilon (exploration.hold_keeps_share): fewer held
# dashes in the phase before the 20th goal, in which that row's U runs were
# caught in the heading-reward trap.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --worlds "u_shape mixed2" \
#     --config config/ablation/screening/final+hold50share_until20+after20_eps0.02.yaml --out DIR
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
    hold_keeps_share: true
  after_convergence:
    n_step: 5
    target_update_every: 500
    from_goals: 20
    epsilon_end: 0.02
reward:
  goal: 1000.0
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
