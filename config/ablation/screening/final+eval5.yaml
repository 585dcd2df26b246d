# Screening row of the README ("What we measured on the way"): the shipped
# config/agent.yaml with a greedy evaluation every 5 training episodes
# instead of 10, so twice as many networks compete to be the kept one
# (model.safetensors: the goal in all eval_runs, then the fewest steps).
# The evaluations draw laser noise from the simulator's stream, so the
# training episodes differ from the shipped run's too.
#   bash scripts/ablation.sh --seeds "6 7 8 9 10" screening/final+eval5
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
  eval_every: 5
