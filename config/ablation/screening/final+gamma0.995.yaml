# Screening row of the README ("What we measured on the way"): the shipped
# configuration with the discount gamma = 0.995 instead of ROBOTIS' 0.99.
# Why: the mixed worlds' paths are 215-300 steps, and 0.99^260 = 0.07, so
# from the start the goal's 1000 is worth about 73, less than the heading
# stream's bound C / (1 - gamma) = 100; with 0.995 it is worth 0.995^260 x
# 1000 = 272 against a bound of 200 (still short of the goal: no trap).
#   bash scripts/experiment.sh --jobs 2 --algorithms pro_dueling \
#     --config config/ablation/screening/final+gamma0.995.yaml --out DIR
# Keys not given take the built-in defaults, the paper's literal reading.
agent:
  gamma: 0.995
  n_step: 3
  replay:
    capacity: 100000
  exploration:
    unit: step
    decay: 0.999
reward:
  goal: 1000.0
