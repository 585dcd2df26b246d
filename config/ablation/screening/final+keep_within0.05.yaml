# Screening row of the README ("What we measured on the way"): the shipped
# configuration with trainer.keep_within 0.05: a later greedy evaluation
# whose mean steps are within 5 % of the fewest so far replaces the kept
# network (model.safetensors). Training is the shipped run's, episode for
# episode; only the kept network can differ.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+keep_within0.05.yaml --out DIR
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 3
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
reward:
  goal: 1000.0
trainer:
  keep_within: 0.05
