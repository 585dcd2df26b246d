# Screening row of the README ("What we measured on the way"): the shipped
# configuration (config/ablation/final.yaml) with every training episode
# starting at a random heading, uniform in [-pi, pi] (trainer.start_yaw_spread;
# the start position and the greedy evaluations stay the task's). Exploring
# starts against the heading-reward trap: a wandering network that starts
# facing another way wanders elsewhere.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+start_yaw.yaml --out DIR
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
  start_yaw_spread: 3.141592653589793
