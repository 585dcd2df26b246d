# Ablation row (scripts/ablation.sh): the paper + 5-step returns and a target copy every 500 learning steps from the episode after its first goal on
# Keys not given take the built-in defaults, the paper's literal reading (config/agent_paper.yaml).
agent:
  after_convergence:
    n_step: 5
    target_update_every: 500
    from_goals: 1
