# Ablation row (scripts/ablation.sh): the paper + the hindsight rescue: from 100 training episodes in a row without a goal until the first goal, each missed episode stored again with the goal where it ended
# Keys not given take the built-in defaults, the paper's literal reading (config/agent_paper.yaml).
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
