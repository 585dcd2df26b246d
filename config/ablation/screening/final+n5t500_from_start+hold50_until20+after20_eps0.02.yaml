# Screening row of the README ("What we measured on the way", session 22):
# final+hold50_until20+after20_eps0.02 with 5-step returns and a target copy
# every 500 learning steps from the start instead of from a goal on, so that
# a U run's first goals travel back as fast as under the shipped switch;
# only epsilon's floor (0.02) still changes at the 20th goal.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --worlds "u_shape mixed2" \
#     --config config/ablation/screening/final+n5t500_from_start+hold50_until20+after20_eps0.02.yaml --out DIR
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 5
  target_update_every: 500
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
    hold_max: 50
    hold_until_goals: 20
  after_convergence:
    from_goals: 20
    epsilon_end: 0.02
reward:
  goal: 1000.0
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
