# Screening row of the README ("What we measured on the way", session 26):
# the shipped configuration (final+hold50_until20+late_eps0.02_from20+restart10_from20)
# with the hindsight rescue acting after 50 goal-less training episodes in a
# row instead of 100 (trainer.hindsight_after_misses: 50). Aimed at held-out
# U seed 18, whose holds before the first goal lead it into the heading-reward
# trap: with the shipped file the rescue acts at episode 101 and its first goal
# comes at 143. A run that finds its goal within 50 episodes is the shipped run,
# bit for bit. Measured on seeds 1-30 and, for seeds 1-10, on the other noise
# draw (add --sim-seed-offset 100); not shipped (it costs mixed2 on seeds 21-30).
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --seeds "1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20" \
#     --config config/ablation/screening/final+hold50_until20+late_eps0.02_from20+restart10_from20+hindsight_after50.yaml --out DIR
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
  hindsight_after_misses: 50
