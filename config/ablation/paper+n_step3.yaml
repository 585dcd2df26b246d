# Ablation row (scripts/ablation.sh): the paper + 3-step returns
# Keys not given take the built-in defaults, the paper's literal reading (config/agent_paper.yaml).
agent:
  n_step: 3
