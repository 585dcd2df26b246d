# Screening row of the README ("What we measured on the way"): the shipped
# config/agent.yaml with 5-step returns (every world converged sooner in the
# final+n_step5 row) and five greedy runs per evaluation instead of three, so
# that the kept network (model.safetensors: all runs reach the goal, then the
# fewest steps) has reached the goal under five draws of laser noise (in the
# n_step5 row one kept network passed its three and failed the summary's
# greedy run). The extra runs draw noise from the simulator's stream, so the
# training episodes differ too.
#   bash scripts/ablation.sh --seeds "1 2 3 4 5 6 7 8 9 10" screening/final+n_step5+eval_runs5
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 5
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
reward:
  goal: 1000.0
trainer:
  eval_runs: 5
