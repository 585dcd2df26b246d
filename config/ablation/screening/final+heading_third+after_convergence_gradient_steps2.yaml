# Screening row of the README ("What we measured on the way", session 19): the
# final+heading_third row (r_goal 3000, r_collide -600, C 1, learning scale
# 1/600) with two gradient steps per control step from the run's first goal on
# (agent.after_convergence.gradient_steps).
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+heading_third+after_convergence_gradient_steps2.yaml --out DIR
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
    from_goals: 1
    gradient_steps: 2
reward:
  goal: 3000.0
  collision: -600.0
  scale: 0.0016666666666666668
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
