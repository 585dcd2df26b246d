# Screening row of the README ("What we measured on the way", session 23):
# the session-22 candidate (final+hold50_until20+late_eps0.02_from20+restart10_from20)
# with its holds starting at the 1st goal (exploration.hold_from_goals: 1)
# instead of the first episode: up to its first goal a run is the run without
# holds, draw for draw. On seeds 11-20 the candidate's holds before the first
# goal led U seed 18 into the heading-reward trap (first goal at episode 143;
# without holds at 20) and slowed the discrete world's convergence.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --worlds "u_shape discrete mixed2 mixed1" --seeds "1 2 ... 20" \
#     --config config/ablation/screening/final+hold50_from1_until20+late_eps0.02_from20+restart10_from20.yaml --out DIR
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
    hold_from_goals: 1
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
