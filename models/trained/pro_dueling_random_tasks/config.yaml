agent:
  algorithm: pro_dueling
  seed: 3
  hidden:
  - 128
  - 64
  aggregation: mean
  optimizer:
    learning_rate: 0.0001
    beta1: 0.9
    beta2: 0.999
    eps: 1e-8
    max_grad_norm: 10.0
  loss: squared
  huber_delta: 1.0
  gamma: 0.999
  batch_size: 128
  learning_starts: 128
  learn_every: 1
  target_update_every: 1000
  double_dqn: false
  replay:
    capacity: 10000
    alpha: 0.6
    beta0: 0.4
    beta_steps: 100000
    epsilon: 1e-6
    priority_clip: null
  exploration:
    kind: exponential
    unit: episode
    start: 1.0
    end: 0.05
    decay: 0.98
    duration: 150
state:
  sectors: 12
  fov_deg: 180.0
  normalize: true
  distance_scale: 5.0
reward:
  kind: paper
  heading: 1.0
  goal: 200.0
  collision: -200.0
  goal_distance: 0.2
  collision_distance: 0.18
  use_contact: true
  scale: 0.005
actions:
  linear_speed: 0.15
  angular_speeds:
  - -1.5
  - -0.75
  - 0.0
  - 0.75
  - 1.5
trainer:
  max_steps: 400
  checkpoint_every: 1
