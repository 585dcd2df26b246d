# Screening row of the README ("What changed in session 27"), shipped as config/agent.yaml:
# the shipped configuration of session 23 (config/ablation/final.yaml) with
# the hindsight rescue also starting after 20 training episodes in a row that
# ended by timeout with no goal yet (trainer.hindsight_after_timeouts: 20),
# not only after 100 goal-less episodes. A timeout is the heading-reward
# trap's signature (a network that wanders without touching anything); a run
# still searching collides now and then. Of the 120 runs of that file on
# seeds 1-30 (the first 150 episodes), only held-out U seed 18 has such a
# streak before its first goal (22, at episodes 41-62); every other run is
# session 23's, bit for bit. Seeds 31-40, run after the choice: U seed 38 only.
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling --seeds "1 2 3 4 5 6 7 8 9 10" \
#     --config config/ablation/screening/final+hindsight_after_timeouts20.yaml --out DIR
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 3
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
    hold_max: 50
    hold_until_goals: 20
    late_end: 0.02
    late_end_from_goals: 20
    restart_after: 10
    restart_epsilon: 0.5
    restart_from_goals: 20
  after_convergence:
    n_step: 5
    target_update_every: 500
    from_goals: 1
reward:
  goal: 1000.0
trainer:
  hindsight_until_goals: 1
  hindsight_after_misses: 100
  hindsight_after_timeouts: 20
