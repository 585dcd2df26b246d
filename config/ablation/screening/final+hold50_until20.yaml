# Screening row of the README ("What we measured on the way", session 21): the
# shipped configuration with temporally extended exploration (exploratory
# actions held for n steps, P(n) ~ n^-2 on 1..50, Dabney et al. 2021) until
# 20 training episodes have reached the goal, the phase in which a run picks
# its way round the obstacles; plain epsilon-greedy after. Session 14 measured
# the same holds on the all995 base, before the hindsight rescue.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --worlds "mixed2 u_shape discrete mixed1" \
#     --config config/ablation/screening/final+hold50_until20.yaml --out DIR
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
    from_goals: 1
reward:
  goal: 1000.0
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
