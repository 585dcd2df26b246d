# Screening row of the README ("What we measured on the way"): the
# final+after_convergence_n_step5_target500 row (the shipped configuration
# until the run has converged, 18 goals in 20 episodes in a row, then 5-step
# returns and a target copy every 500 learning steps) with Adam's learning
# rate halved at the same time, to 5e-5 (agent.after_convergence.learning_rate):
# smaller steps once the task is learnt, against the dips after convergence.
# Half the rate from the start had slowed learning in the mixed worlds (the
# final+lr5e-5 row). Bit for bit the shipped run until convergence.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+after_convergence_n_step5_target500_lr5e-5.yaml --out DIR
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 3
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
  after_convergence:
    n_step: 5
    target_update_every: 500
    learning_rate: 5.0e-5
reward:
  goal: 1000.0
