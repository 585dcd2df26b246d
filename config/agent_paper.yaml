# The paper's protocol read literally: Table II's "attenuation factor" 0.999
# as the discount gamma, one-step targets, the 10,000-transition replay of
# Table II, r_goal = 200. These were the defaults before the learning study of
# the README ("Results", "Where we differ from the paper"); train with them by
#   roslaunch pro_dueling train_mixed.launch config:=$(rospack find pro_dueling)/config/agent_paper.yaml
#   target/release/pd_train_sim train --config config/agent_paper.yaml ...
#   bash scripts/experiment.sh --config config/agent_paper.yaml
# Unknown keys are errors.

agent:
  # dqn | pro_dueling | dueling | per
  #   dqn:         plain head, uniform replay     (the paper's baseline)
  #   pro_dueling: dueling head, SumTree PER      (the paper's algorithm)
  #   dueling:     dueling head, uniform replay   (ablation)
  #   per:         plain head, SumTree PER        (ablation)
  algorithm: pro_dueling
  seed: 1
  hidden: [128, 64]            # Fig. 4: FC 128 -> FC 64
  aggregation: mean            # mean: Q = V + A - mean(A) (Wang et al.); sum: Eq. 4 literally
  optimizer:
    learning_rate: 1.0e-4      # Table II
    beta1: 0.9                 # PyTorch Adam defaults (paper silent)
    beta2: 0.999
    eps: 1.0e-8
    max_grad_norm: 10.0        # global-norm clipping; null = off
  loss: squared                # squared: 0.5 * delta^2 (Eq. 1); huber
  huber_delta: 1.0
  gamma: 0.999                 # Table II "attenuation factor", read as the discount
  batch_size: 128              # Table II "number of learning experiences per round"
  learning_starts: 128         # learn once the buffer holds one batch
  learn_every: 1               # one learning step per control step
  gradient_steps: 1            # gradient steps (batches) per learning step
  target_update_every: 1000    # learning steps between target-network copies
  target_tau: 1.0              # hard copies
  n_step: 1                    # one-step Q-learning
  n_step_cut: never            # exploratory: n-step returns end before a non-greedy action (not in the paper, README)
  double_dqn: false            # the paper has none
  act_average: null            # weight of the acting network's moving average; null: the online network acts
  eval_average: null           # the same average for the evaluations and the kept model only; null: none
  after_convergence: null      # {n_step, target_update_every, learning_rate, gradient_steps, epsilon_end, temperature, n_step_cut, double_dqn, from_goals}: values that
                               #   replace the ones above (epsilon_end, temperature: exploration's) after the run's from_goals-th goal, or
                               #   once 18 of 20 training episodes in a row reached the goal (not in the paper, README)
  replay:
    capacity: 10000            # Table II
    alpha: 0.6                 # Schaul et al. 2016, proportional variant
    beta0: 0.4                 # Schaul et al. 2016
    beta_steps: 100000         # beta -> 1 linearly over this many learning steps
    epsilon: 1.0e-6            # added to |TD error|
    priority_clip: null        # cap on |TD error| for priorities; null = none
  exploration:
    kind: exponential          # exponential | linear
    unit: episode              # episode | step
    start: 1.0
    end: 0.05
    decay: 0.98                # per unit (exponential)
    duration: 150              # units from start to end (linear)
    restart_after: null        # training episodes in a row without a goal after which epsilon starts
    restart_epsilon: 0.5       #   again from restart_epsilon (null: never; not in the paper; README,
                               #   "What the trap is")
    restart_from_goals: null   # restart only once this many training episodes reached the goal (null: from the start)
    hold_max: null             # an exploratory action is held for n steps, P(n) ~ n^-hold_exponent on
    hold_exponent: 2.0         #   1..hold_max (Dabney et al. 2021; null: one step; not in the paper, README)
    hold_keeps_share: false    # true: holds start with probability epsilon / mean hold, so that epsilon stays
                               #   the share of exploratory steps (false: Dabney et al.'s epsilon per start)
    hold_until_goals: null     # hold only until this many training episodes reached the goal (null: always)
    hold_from_goals: null      #   hold only once this many training episodes reached the goal (null: from the start)
    temperature: null          # exploratory actions drawn from softmax(Q / T) of the acting network, not uniformly
                               #   (Boltzmann exploration; null: uniform, the paper's; measured, not shipped, README)
    late_end: null             # epsilon's floor once late_end_from_goals training episodes reached the goal, in place
    late_end_from_goals: null  #   of end and after_convergence.epsilon_end (null: no change; not in the paper; README)

state:
  sectors: 12                  # 12 sector minima ...
  fov_deg: 180.0               # ... over the front 180 degrees (15 degrees each)
  normalize: true              # network input: ranges/range_max, D_g/distance_scale, theta/pi
  distance_scale: 5.0          # metres

reward:
  kind: null                   # paper (Eq. 5) | sparse; null = sparse for dqn, paper otherwise
  heading: 1.0                 # C: +C if |theta_g| < pi/2 else -C, every step
  goal: 200.0                  # r_goal
  collision: -200.0            # r_collide
  goal_distance: 0.2           # c_d, metres
  collision_distance: 0.18     # c_o, metres from the laser at the robot centre
  use_contact: true            # a simulator contact also ends the episode as a collision
  scale: 0.005                 # rewards x this before learning (Q in units of ~1); records keep the units above
  shaping: none                # none | geodesic: learn from R + gamma*Phi(s') - Phi(s), Phi = -w * (distance
                               #   to the goal round the map's obstacles); Ng et al. 1999; not in the paper
  shaping_weight: 10.0         # w, reward units per metre
  late_heading: null           # C from the episode after the run's late_heading_from_goals-th goal on (null: C for
  late_heading_from_goals: null #  the whole run; not in the paper, whose C is any positive integer; README)

actions:                       # Table I
  linear_speed: 0.15           # m/s, constant
  angular_speeds: [-1.5, -0.75, 0.0, 0.75, 1.5]   # rad/s for actions 0..4

trainer:
  max_steps: 400               # Table II; reaching it is a timeout (truncation, bootstrapped)
  checkpoint_every: 1          # episodes between checkpoints
  eval_every: 10               # greedy run of the task every N episodes and at the end (0: never);
                               # model.safetensors is the network of the best one (goal, then fewest steps)
  eval_runs: 3                 # greedy runs per evaluation (each with other laser noise); all must reach the goal
  keep_within: 0.0             # a later evaluation whose mean steps are below (1 + this) x the fewest so far
                               # replaces the kept network (0: only fewer steps do; 0.05 measured, README)
  start_yaw_spread: 0.0        # training episodes start at the task's yaw + uniform [-this, this] rad (0: the
                               # paper's fixed start; evaluations always start there; not in the paper, README)
  start_yaw_until_goals: null  # draw start headings only until this many training episodes reached the goal
                               # (null: the whole run)
  hindsight_until_goals: null  # missed episodes stored again with the goal where they ended (HER, Andrychowicz
  hindsight_after_misses: 0    #   et al. 2017) until this many goals, once this many misses in a row; null: never
  hindsight_after_timeouts: null #  ... or once this many timeouts in a row (null: misses only; ours: 20)
  timeout_terminal: false      # true: a timeout's last transition is stored as terminal (not in the paper, README)
