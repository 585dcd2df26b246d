# Screening row of the README ("What we measured on the way", session 16): the
# shipped configuration with temporally extended exploration (exploratory
# actions held for n steps, P(n) ~ n^-2 on 1..50, Dabney et al. 2021) only
# until the run's first goal, the phase in which the heading-reward trap
# catches runs; from the first goal on the run is plain epsilon-greedy, with
# the shipped after-goal switch.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling --worlds "u_shape mixed2" \
#     --config config/ablation/screening/final+hold50_until1.yaml --out DIR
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
    hold_until_goals: 1
  after_convergence:
    n_step: 5
    target_update_every: 500
    from_goals: 1
reward:
  goal: 1000.0
