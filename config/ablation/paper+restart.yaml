# Ablation row (scripts/ablation.sh): the paper + epsilon's restart: from the 20th goal on, epsilon starts again from 0.5 after 10 training episodes in a row without a goal
# Keys not given take the built-in defaults, the paper's literal reading (config/agent_paper.yaml).
agent:
  exploration:
    restart_after: 10
    restart_epsilon: 0.5
    restart_from_goals: 20
