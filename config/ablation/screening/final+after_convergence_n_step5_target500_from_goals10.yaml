# Screening row of the README ("What we measured on the way"): the shipped
# after-convergence switch (5-step returns, a target copy every 500 learning
# steps) made at the start of the episode after the run's goal number 10
# (agent.after_convergence.from_goals) instead of at convergence. From the
# start these settings converged sooner but caught runs in the heading-reward
# trap before their first goals; from the goal on, this row asks whether they
# bring convergence forward without that trap.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+after_convergence_n_step5_target500_from_goals10.yaml --out DIR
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
    from_goals: 10
reward:
  goal: 1000.0
