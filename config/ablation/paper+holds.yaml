# Ablation row (scripts/ablation.sh): the paper + held exploratory actions until the 20th goal: each exploratory action is held for n steps, P(n) ~ n^-2 on 1..50 (Dabney et al. 2021)
# Keys not given take the built-in defaults, the paper's literal reading (config/agent_paper.yaml).
agent:
  exploration:
    hold_max: 50
    hold_until_goals: 20
