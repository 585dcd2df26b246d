# Ablation row (scripts/ablation.sh): the paper's protocol read literally, no change
# Keys not given take the built-in defaults, the paper's literal reading (config/agent_paper.yaml).
agent: {}
