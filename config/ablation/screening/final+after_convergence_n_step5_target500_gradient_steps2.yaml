# Screening row of the README ("What we measured on the way"): the
# after-convergence row (final+after_convergence_n_step5_target500.yaml)
# with two gradient steps per control step once the run has converged
# (agent.after_convergence.gradient_steps). From the start, two gradient
# steps lifted the lowest windows after convergence in three worlds but
# delayed U's convergence (the final+gradient_steps2 row); after convergence
# they cannot delay it. Bit for bit the shipped run until convergence.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+after_convergence_n_step5_target500_gradient_steps2.yaml --out DIR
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
    gradient_steps: 2
reward:
  goal: 1000.0
