# Ablation row (scripts/ablation.sh): the paper + a 100,000-transition replay
# Keys not given take the built-in defaults, the paper's literal reading (config/agent_paper.yaml).
agent:
  replay:
    capacity: 100000
