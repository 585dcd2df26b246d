# Ablation row (scripts/ablation.sh): the shipped configuration without agent.after_convergence (the shipped configuration up to session 14)
# Keys not given take the built-in defaults, the paper's literal reading (config/agent_paper.yaml).
agent:
  gamma: 0.99
  n_step: 3
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
reward:
  goal: 1000.0
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
