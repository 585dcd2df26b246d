# Screening row of the README ("What we measured on the way"): the
# after-convergence row (final+after_convergence_n_step5_target500.yaml)
# with epsilon's floor lowered from 0.05 to 0.01 once the run has converged
# (agent.after_convergence.epsilon_end), the floor of Rainbow and Dopamine.
# In the dips after convergence most episodes end in collisions at varied
# step counts on routes that the greedy network completes: this row asks how
# many of them the exploratory turns cause. Bit for bit the shipped run until
# convergence.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+after_convergence_n_step5_target500_eps0.01.yaml --out DIR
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
    epsilon_end: 0.01
reward:
  goal: 1000.0
