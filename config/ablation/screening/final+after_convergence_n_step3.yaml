# Screening row of the README ("What we measured on the way", session 17): the
# shipped configuration with 3-step returns kept after the first goal (the
# switch only shortens the target period to 500 learning steps). Uncorrected
# n-step returns learn the value of the epsilon-greedy behaviour, which favours
# the route that exploratory steps cannot spoil; the question is whether
# shorter returns after the first goal keep mixed2's shorter way round.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling --worlds mixed2 \
#     --config config/ablation/screening/final+after_convergence_n_step3.yaml --out DIR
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
    n_step: 3
    target_update_every: 500
    from_goals: 1
reward:
  goal: 1000.0
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
