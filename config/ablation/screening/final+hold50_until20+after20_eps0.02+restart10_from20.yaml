# Screening row of the README ("What we measured on the way", session 22):
# final+hold50_until20+after20_eps0.02+restart10 with restarts only from
# the 20th goal on (exploration.restart_from_goals), so that they leave the
# search for the first goals alone: final+hold50_until20+after20_eps0.02
# (below) with epsilon started again
# from 0.5 after 10 training episodes in a row without a goal
# (exploration.restart_after): a way out of the heading-reward trap after
# convergence, which the 0.02 floor escapes less often than 0.05. The row
# it extends, session 21:
# final+hold50_until20 (exploratory actions held until 20 training episodes
# have reached the goal: the phase in which a run picks its way round the
# obstacles), and the after-goal switch moved from the 1st goal to the 20th,
# with epsilon's floor at 0.02 from then on: a run that has found a narrow
# short way explores less into its walls once it has picked it.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --worlds "mixed2 u_shape discrete mixed1" \
#     --config config/ablation/screening/final+hold50_until20+after20_eps0.02+restart10_from20.yaml --out DIR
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
    restart_after: 10
    restart_epsilon: 0.5
    restart_from_goals: 20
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
