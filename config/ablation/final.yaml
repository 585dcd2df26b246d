# Ablation row (scripts/ablation.sh): the shipped configuration of session 23, the one the ablation measured; the
# shipped config/agent.yaml adds trainer.hindsight_after_timeouts: 20 (session 27), which acts in none of this row's 20 runs
# on seeds 1-5 (none has 20 timeouts in a row before its first goal), so they are the shipped file's runs too.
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
