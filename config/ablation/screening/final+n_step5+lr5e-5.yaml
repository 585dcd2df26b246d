# Screening row of the README ("What we measured on the way"): the shipped
# config/agent.yaml with 5-step returns (faster propagation: every world
# converged sooner in the final+n_step5 row) and half Table II's learning rate
# (smaller steps against the dips after convergence: better in the simple
# worlds, slower in the mixed ones in the final+lr5e-5 row).
#   bash scripts/ablation.sh --seeds "6 7 8 9 10" screening/final+n_step5+lr5e-5
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 5
  optimizer:
    learning_rate: 5.0e-5
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
reward:
  goal: 1000.0
