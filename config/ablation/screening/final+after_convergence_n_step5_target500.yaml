# Screening row of the README ("What we measured on the way"): the shipped
# configuration (config/ablation/final.yaml), which no run of seeds 1-10 has
# lost to the heading-reward trap under either noise draw, until the run has
# converged (18 goals in 20 episodes in a row), then 5-step returns and a
# target copy every 500 learning steps (agent.after_convergence): the
# settings under which the dips after convergence were fewest
# (n_step5+target500 rows), but which caught runs in the trap before their
# first goals. Bit for bit the shipped run until convergence.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+after_convergence_n_step5_target500.yaml --out DIR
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
reward:
  goal: 1000.0
