# Screening row of the README ("What we measured on the way"): the shipped
# config/agent.yaml with the collision test of Eq. 5 (min_x < c_o) on the
# state's 12 sector readings (front 180 degrees) instead of every ray of the
# 360-degree scan: an episode then never ends on a reading the agent cannot
# see (a simulator contact still ends it). After converging, the shipped
# runs' dips were mostly collisions (mixed2 seed 6: 15 of 25 episodes,
# 125-150).
# Measured on seeds 6-10, where the shipped configuration had its lowest
# post-convergence windows:
#   bash scripts/ablation.sh --seeds "6 7 8 9 10" screening/final+collision_state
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
  collision_rays: state
