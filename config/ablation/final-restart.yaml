# Ablation row (scripts/ablation.sh): the shipped configuration without epsilon's restarts (no restart after 10 goal-less episodes from the 20th goal on)
# Keys not given take the built-in defaults, the paper's literal reading (config/agent_paper.yaml).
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
  after_convergence:
    n_step: 5
    target_update_every: 500
    from_goals: 1
reward:
  goal: 1000.0
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
