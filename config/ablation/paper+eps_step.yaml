# Ablation row (scripts/ablation.sh): the paper + the other reading of Table II's 0.999 (epsilon decay per step, gamma 0.99)
# Keys not given take the built-in defaults, the paper's literal reading (config/agent_paper.yaml).
agent:
  gamma: 0.99
  exploration:
    unit: step
    decay: 0.999
