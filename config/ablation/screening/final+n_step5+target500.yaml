# Screening row of the README ("What we measured on the way"): the shipped
# config/agent.yaml with 5-step returns and a target copy every 500 learning
# steps instead of 1000. In the dips after convergence the robot hits the same
# obstacle episode after episode; a collision's penalty reaches n steps back
# at once and further back only through target copies, so both changes make
# the correction travel faster.
#   bash scripts/ablation.sh --seeds "6 7 8 9 10" screening/final+n_step5+target500
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 5
  target_update_every: 500
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
reward:
  goal: 1000.0
