# Screening row of the README ("What we measured on the way"): the shipped
# config/agent.yaml with Adam's epsilon at 1.5e-4 (Hessel et al. 2018, Rainbow)
# instead of PyTorch's default 1e-8. Near convergence the TD errors and so
# Adam's second-moment estimates shrink; with a tiny epsilon each step stays
# about the learning rate in size whatever the gradient, which is a suspect in
# the dips after convergence. The paper does not name Adam's epsilon.
# Measured on seeds 6-10, where the shipped configuration had its lowest
# post-convergence windows:
#   bash scripts/ablation.sh --seeds "6 7 8 9 10" screening/final+adam_eps1.5e-4
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.99
  n_step: 3
  optimizer:
    eps: 1.5e-4
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
reward:
  goal: 1000.0
