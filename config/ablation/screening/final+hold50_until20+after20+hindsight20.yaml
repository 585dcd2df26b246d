# Screening row of the README ("What we measured on the way", session 21):
# final+hold50_until20+after20_eps0.02+hindsight20 with epsilon's floor left
# at 0.05 after the switch at the 20th goal: that row's one trapped U run was
# caught after its 22nd goal, under the 0.02 floor.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --worlds "u_shape mixed2" \
#     --config config/ablation/screening/final+hold50_until20+after20+hindsight20.yaml --out DIR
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
  after_convergence:
    n_step: 5
    target_update_every: 500
    from_goals: 20
reward:
  goal: 1000.0
trainer:
  hindsight_until_goals: 20
  hindsight_after_misses: 100
