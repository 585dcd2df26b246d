# Screening row of the README ("What we measured on the way"): the
# final+n_step5+target500+eps_decay0.9995 row (every goal met in discrete,
# U and mixed1 on seeds 1-10, but a trap and a dip in mixed2) with the
# discount gamma = 0.995 instead of 0.99, so that the goal outweighs the
# heading stream from the start of mixed2's 215-300-step paths
# (0.995^260 x 1000 = 272 against C / (1 - gamma) = 200; with 0.99: 73 against 100).
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+n_step5+target500+eps_decay0.9995+gamma0.995.yaml --out DIR
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.995
  n_step: 5
  target_update_every: 500
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.9995
reward:
  goal: 1000.0
