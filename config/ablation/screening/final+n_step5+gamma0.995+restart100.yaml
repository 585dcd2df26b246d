# Screening row of the README ("What we measured on the way"): the row
# final+n_step5+gamma0.995 with exploration.restart_after: 100
# (epsilon starts again from 0.5 after 100 training episodes in a row
# without a goal), run on the seeds that row left in the heading-reward trap.
agent:
  gamma: 0.995
  n_step: 5
  replay:
    capacity: 100000
  exploration:
    restart_after: 100
    restart_epsilon: 0.5
    unit: step
    decay: 0.999
reward:
  goal: 1000.0
