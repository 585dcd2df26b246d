# Ablation row (scripts/ablation.sh): the paper + epsilon's floor at 0.02 from the 20th goal on
# Keys not given take the built-in defaults, the paper's literal reading (config/agent_paper.yaml).
agent:
  exploration:
    late_end: 0.02
    late_end_from_goals: 20
