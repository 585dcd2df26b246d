# Ablation row (scripts/ablation.sh): the paper + r_goal 1000
# Keys not given take the built-in defaults, the paper's literal reading (config/agent_paper.yaml).
reward:
  goal: 1000.0
